# The whole-body IK per call (Google Benchmark; docs/ik.md, "Speed"): needs MuJoCo.
find_package(benchmark QUIET)
if(benchmark_FOUND AND TARGET cpwalk::mujoco)
  add_executable(bench_ik ${CMAKE_CURRENT_LIST_DIR}/bench_ik.cpp)
  target_link_libraries(bench_ik PRIVATE cpwalk::mujoco benchmark::benchmark)
  target_compile_options(bench_ik PRIVATE -Wall -Wextra)
endif()
