# Tests of the MuJoCo adapter: every tests/mujoco/test_*.cpp in one GoogleTest executable.
file(GLOB CPWALK_MUJOCO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(CPWALK_MUJOCO_TESTS)
  add_executable(cpwalk_mujoco_tests ${CPWALK_MUJOCO_TESTS}
    ${CMAKE_CURRENT_SOURCE_DIR}/../common/counting_allocator.cpp)
  target_link_libraries(cpwalk_mujoco_tests PRIVATE cpwalk::mujoco GTest::gtest_main)
  target_compile_definitions(cpwalk_mujoco_tests PRIVATE
    CPWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CPWALK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(cpwalk_mujoco_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
endif()
