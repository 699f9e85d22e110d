# Examples are built and run by the tests.
add_executable(example_minimal_loop minimal_loop.cpp)
target_link_libraries(example_minimal_loop PRIVATE cpwalk::cpwalk)
if(CPWALK_BUILD_TESTS)
  add_test(NAME example_minimal_loop COMMAND example_minimal_loop)
endif()
# The minimal Python loop (examples/minimal_loop.py) on the build-tree package.
if(CPWALK_BUILD_TESTS AND TARGET cpwalk_python)
  add_test(NAME example_minimal_loop_python
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/minimal_loop.py)
  set_tests_properties(example_minimal_loop_python PROPERTIES ENVIRONMENT
                       "${CPWALK_PYTHON_TEST_ENV}")
endif()
