# `cpwalk serve` (docs/serve.md): protocol, static files and simulation thread (GoogleTest), and
# the end-to-end test in headless Chromium on each simulator.
file(GLOB CPWALK_SERVE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(cpwalk_serve_tests ${CPWALK_SERVE_TESTS})
target_link_libraries(cpwalk_serve_tests PRIVATE cpwalk::serve GTest::gtest_main)
gtest_discover_tests(cpwalk_serve_tests DISCOVERY_TIMEOUT 60)

if(TARGET cpwalk_cli)
  set(CPWALK_SERVE_SIMS lipm)
  if(TARGET cpwalk_mujoco)
    list(APPEND CPWALK_SERVE_SIMS mujoco)
  endif()
  foreach(sim IN LISTS CPWALK_SERVE_SIMS)
    add_test(NAME serve_browser_${sim}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_browser.py
              $<TARGET_FILE:cpwalk_cli> ${sim} ${CMAKE_CURRENT_BINARY_DIR}/browser_${sim})
    # 77: chromium is not installed (the test says so)
    set_tests_properties(serve_browser_${sim} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
                         RUN_SERIAL TRUE)
  endforeach()
endif()
