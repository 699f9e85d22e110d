# Oracle tests for the QP solver: independent solvers re-solve random problems.
#  * qp_oracle_alglib: GoogleTest executable comparing with ALGLIB minqp (GPL, test-only link).
#  * qp_dump_tool + check_cvxopt.py: dump random problems with our answers, re-solve with
#    cvxopt (/usr/bin/python3, python3-cvxopt) and compare.

# libalglib-dev is installed by scripts/install_deps.sh: a missing oracle is an error, not a skip.
find_package(ALGLIB REQUIRED PATHS /usr/lib/x86_64-linux-gnu/cmake/ALGLIB)
if(ALGLIB_FOUND AND ALGLIB_LIB)
  add_executable(qp_oracle_alglib test_qp_alglib.cpp)
  target_include_directories(qp_oracle_alglib PRIVATE ${ALGLIB_INCLUDE_DIRS}/..)
  target_link_libraries(qp_oracle_alglib PRIVATE cpwalk::cpwalk ${ALGLIB_LIB} GTest::gtest_main)
  gtest_discover_tests(qp_oracle_alglib TEST_PREFIX "qp_oracle." DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "ALGLIB not found (libalglib-dev): qp_oracle_alglib not built")
endif()

add_executable(qp_dump_tool qp_dump_tool.cpp)
target_link_libraries(qp_dump_tool PRIVATE cpwalk::cpwalk)

set(QP_DUMP_FILE ${CMAKE_CURRENT_BINARY_DIR}/qp_random_problems.txt)
add_test(NAME qp_oracle_dump COMMAND qp_dump_tool ${QP_DUMP_FILE} 200 1)
set_tests_properties(qp_oracle_dump PROPERTIES FIXTURES_SETUP qp_dump)
if(EXISTS /usr/bin/python3)
  add_test(NAME qp_oracle_cvxopt
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_cvxopt.py ${QP_DUMP_FILE})
  set_tests_properties(qp_oracle_cvxopt PROPERTIES FIXTURES_REQUIRED qp_dump TIMEOUT 600)
endif()
