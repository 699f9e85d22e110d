# A minimal downstream project: uses only the installed cpwalk package. It sets no C++ standard on
# purpose: the exported target carries cxx_std_20 (the public headers need C++20), so a consumer
# that links cpwalk::cpwalk compiles them whatever its compiler's default standard is.
cmake_minimum_required(VERSION 3.20)
project(cpwalk_consumer LANGUAGES CXX)

option(CPWALK_EXPECT_MUJOCO "Fail unless the installed cpwalk provides cpwalk::mujoco" OFF)
if(CPWALK_EXPECT_MUJOCO)
  find_package(cpwalk REQUIRED COMPONENTS mujoco)
else()
  find_package(cpwalk REQUIRED)
endif()
message(STATUS "cpwalk_DIR = ${cpwalk_DIR}, version ${cpwalk_VERSION}, data ${cpwalk_DATA_DIR}")
if(CPWALK_EXPECTED_PREFIX)
  file(REAL_PATH "${cpwalk_DIR}" found_dir)
  file(REAL_PATH "${CPWALK_EXPECTED_PREFIX}" expected_dir)
  string(FIND "${found_dir}" "${expected_dir}/" pos)
  if(NOT pos EQUAL 0)
    message(FATAL_ERROR "cpwalk was found at ${found_dir}, not in ${expected_dir}")
  endif()
endif()

add_executable(cpwalk_consumer main.cpp)
target_link_libraries(cpwalk_consumer PRIVATE cpwalk::cpwalk)

if(TARGET cpwalk::mujoco)
  add_executable(cpwalk_consumer_mujoco mujoco_main.cpp)
  target_link_libraries(cpwalk_consumer_mujoco PRIVATE cpwalk::mujoco)
endif()
