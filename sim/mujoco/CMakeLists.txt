# cpwalk::mujoco — the MuJoCo adapter (optional component): robot model loading, whole-body IK,
# state estimation, the full-robot closed loop and headless rendering. Depends on the core
# library, never the other way round.
find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
file(GLOB CPWALK_MUJOCO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cpwalk_mujoco ${CPWALK_MUJOCO_SOURCES})
add_library(cpwalk::mujoco ALIAS cpwalk_mujoco)
target_include_directories(cpwalk_mujoco PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cpwalk_mujoco PUBLIC cpwalk::cpwalk mujoco::mujoco PRIVATE OpenGL::EGL OpenGL::OpenGL)
target_compile_options(cpwalk_mujoco PRIVATE -Wall -Wextra)
target_compile_definitions(cpwalk_mujoco PRIVATE
  CPWALK_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cpwalk"
  CPWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(cpwalk_mujoco PROPERTIES POSITION_INDEPENDENT_CODE ON)
