# A minimal downstream project: uses only the installed cpwalk package.
cmake_minimum_required(VERSION 3.20)
project(cpwalk_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cpwalk REQUIRED)
message(STATUS "cpwalk_DIR = ${cpwalk_DIR}, version ${cpwalk_VERSION}")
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
