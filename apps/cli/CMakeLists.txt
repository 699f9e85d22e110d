find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
add_executable(cpwalk_cli main.cpp)
set_target_properties(cpwalk_cli PROPERTIES OUTPUT_NAME cpwalk)
target_include_directories(cpwalk_cli PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(cpwalk_cli PRIVATE cpwalk::cpwalk)
install(TARGETS cpwalk_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(cpwalk_cli PRIVATE
  CPWALK_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cpwalk"
  CPWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET cpwalk_mujoco)
  target_link_libraries(cpwalk_cli PRIVATE cpwalk::mujoco)
  target_compile_definitions(cpwalk_cli PRIVATE CPWALK_HAVE_MUJOCO=1)
endif()
