# cpwalk_serve — `cpwalk serve` / `cpwalk view` (docs/serve.md): the message protocol (pure), the
# simulation thread and the HTTP + WebSocket server (Boost.Beast, header-only in Boost 1.74),
# and the page (serve/web/, three.js from Debian's libjs-three). Depends on the core library and,
# when built, the MuJoCo adapter; the core library never depends on it.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
# Both plants run through the one closed loop (ClosedLoop, cpwalk/sim/closed_loop.hpp).
set(CPWALK_SERVE_SOURCES src/protocol.cpp src/messages.cpp src/sim_loop.cpp src/server.cpp
                         src/controller_frame.cpp src/live_closed_loop.cpp)
add_library(cpwalk_serve STATIC ${CPWALK_SERVE_SOURCES})
add_library(cpwalk::serve ALIAS cpwalk_serve)
target_include_directories(cpwalk_serve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cpwalk_serve PUBLIC cpwalk::cpwalk nlohmann_json::nlohmann_json
                                          Boost::headers Threads::Threads)
target_compile_options(cpwalk_serve PRIVATE -Wall -Wextra -Wpedantic)
if(TARGET cpwalk_mujoco)
  target_sources(cpwalk_serve PRIVATE src/live_mujoco.cpp)
  target_link_libraries(cpwalk_serve PUBLIC cpwalk::mujoco)
  target_compile_definitions(cpwalk_serve PUBLIC CPWALK_SERVE_HAVE_MUJOCO=1)
endif()
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cpwalk/serve/web)
