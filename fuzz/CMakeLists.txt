# libFuzzer targets for cpwalk (docs/robustness.md, "Hostile input"). A separate CMake project
# built with Debian's clang (libclang-rt-14-dev provides libFuzzer and the sanitizer runtimes):
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
# or simply: bash scripts/fuzz.sh [SECONDS] (which builds with -O1 -g1 and assertions on)
# The library is compiled from the parent project (CPWALK_SANITIZE) and the targets here, all
# with coverage instrumentation for libFuzzer (-fsanitize=fuzzer-no-link) and AddressSanitizer +
# UndefinedBehaviorSanitizer; each target links libFuzzer's main (-fsanitize=fuzzer).
cmake_minimum_required(VERSION 3.20)
project(cpwalk_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (-DCMAKE_CXX_COMPILER=clang++), "
                      "not ${CMAKE_CXX_COMPILER_ID}")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CPWALK_SANITIZE ON CACHE BOOL "" FORCE)
set(CPWALK_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(CPWALK_BUILD_BENCH OFF CACHE BOOL "" FORCE)
set(CPWALK_BUILD_APPS OFF CACHE BOOL "" FORCE)
set(CPWALK_WITH_MUJOCO OFF CACHE BOOL "" FORCE)
set(CPWALK_WITH_PYTHON OFF CACHE BOOL "" FORCE)
set(CPWALK_WITH_SERVE OFF CACHE BOOL "" FORCE)
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=undefined)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. cpwalk EXCLUDE_FROM_ALL)
# Comparison tracing in the library's dense linear algebra (Eigen's loops) took half of the
# controller target's time: the library keeps edge coverage only; the targets keep everything.
target_compile_options(cpwalk PRIVATE -fno-sanitize-coverage=trace-cmp)

foreach(target IN ITEMS fuzz_scenario_loader fuzz_controller_cycle)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE cpwalk::cpwalk)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The message parser of `cpwalk serve`: its pure protocol unit, compiled here (the server and
# its Boost networking are not part of the fuzz build).
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(fuzz_serve_protocol fuzz_serve_protocol.cpp ../serve/src/protocol.cpp)
target_include_directories(fuzz_serve_protocol PRIVATE ../serve/include)
target_link_libraries(fuzz_serve_protocol PRIVATE cpwalk::cpwalk nlohmann_json::nlohmann_json)
target_link_options(fuzz_serve_protocol PRIVATE -fsanitize=fuzzer,address,undefined)
