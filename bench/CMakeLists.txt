# Benchmarks are programs, not tests. Each bench/*.cmake fragment adds its own targets.
file(GLOB CPWALK_BENCH_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${CPWALK_BENCH_FRAGMENTS})
  include(${f})
endforeach()
