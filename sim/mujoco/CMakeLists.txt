# cpwalk::mujoco — the MuJoCo adapter (optional component): robot model loading, whole-body IK,
# state estimation, the full-robot closed loop and headless rendering. Depends on the core
# library, never the other way round.
find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
# `cpwalk robot import` edits MJCF with tinyxml2 (Debian libtinyxml2-dev, its CMake config).
find_package(tinyxml2 CONFIG REQUIRED)
file(GLOB CPWALK_MUJOCO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cpwalk_mujoco ${CPWALK_MUJOCO_SOURCES})
add_library(cpwalk::mujoco ALIAS cpwalk_mujoco)
target_include_directories(cpwalk_mujoco PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cpwalk_mujoco PUBLIC cpwalk::cpwalk mujoco::mujoco PRIVATE OpenGL::EGL OpenGL::OpenGL
                      tinyxml2::tinyxml2)
target_compile_options(cpwalk_mujoco PRIVATE -Wall -Wextra)
set_target_properties(cpwalk_mujoco PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME mujoco)

# Installed next to the core library, in its own export set (cpwalk::mujoco, loaded by
# cpwalkConfig.cmake when present), with its headers and the robot model.
install(TARGETS cpwalk_mujoco EXPORT cpwalkMujocoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/cpwalk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cpwalkMujocoTargets NAMESPACE cpwalk::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cpwalk)
