# QP solver benchmark: cpwalk::qp vs ALGLIB minqp (ALGLIB is GPL: linked by this program only,
# never by the library).
find_package(ALGLIB QUIET PATHS /usr/lib/x86_64-linux-gnu/cmake/ALGLIB)
if(ALGLIB_FOUND AND ALGLIB_LIB)
  add_executable(bench_qp_alglib ${CMAKE_CURRENT_LIST_DIR}/bench_qp_alglib.cpp)
  target_include_directories(bench_qp_alglib PRIVATE ${ALGLIB_INCLUDE_DIRS}/..)
  target_link_libraries(bench_qp_alglib PRIVATE cpwalk::cpwalk ${ALGLIB_LIB})
else()
  message(STATUS "ALGLIB not found: bench_qp_alglib not built")
endif()

# ALGLIB on exactly the controller's QPs (Table I loop), next to cpwalk's solver.
if(ALGLIB_FOUND AND ALGLIB_LIB)
  add_executable(bench_controller_qps ${CMAKE_CURRENT_LIST_DIR}/bench_controller_qps.cpp)
  target_include_directories(bench_controller_qps PRIVATE ${ALGLIB_INCLUDE_DIRS}/..)
  target_link_libraries(bench_controller_qps PRIVATE cpwalk::cpwalk ${ALGLIB_LIB})
endif()
