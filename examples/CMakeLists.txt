# Examples are built and run by the tests.
add_executable(example_minimal_loop minimal_loop.cpp)
target_link_libraries(example_minimal_loop PRIVATE cpwalk::cpwalk)
if(CPWALK_BUILD_TESTS)
  add_test(NAME example_minimal_loop COMMAND example_minimal_loop)
endif()
