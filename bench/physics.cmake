# The full robot's physics timed in its closed loop (issue 15, docs/performance.md): needs MuJoCo.
if(TARGET cpwalk::mujoco)
  add_executable(bench_physics ${CMAKE_CURRENT_LIST_DIR}/bench_physics.cpp)
  target_link_libraries(bench_physics PRIVATE cpwalk::mujoco)
  target_compile_options(bench_physics PRIVATE -Wall -Wextra)
endif()
