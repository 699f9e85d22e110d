# Packaging test: install this build tree into a temporary prefix, build a tiny consumer project
# against it with find_package(cpwalk), run it, and check the installed CLI and data files.
# Everything happens in one ctest test (see packaging_test.cmake).
set(CPWALK_PACKAGING_DIR ${CMAKE_BINARY_DIR}/packaging)
add_test(NAME packaging_install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DWORK_DIR=${CPWALK_PACKAGING_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCONFIG=$<CONFIG>
    -DGENERATOR=${CMAKE_GENERATOR}
    -DWITH_MUJOCO=$<IF:$<TARGET_EXISTS:cpwalk_mujoco>,ON,OFF>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging_test.cmake)
set_tests_properties(packaging_install_consumer PROPERTIES TIMEOUT 900 LABELS packaging)

add_test(NAME clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(clang_format PROPERTIES TIMEOUT 300 LABELS format)
