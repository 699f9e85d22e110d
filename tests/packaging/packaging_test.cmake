# Run with cmake -P; variables: BUILD_DIR, WORK_DIR, CONSUMER_SOURCE_DIR, CXX_COMPILER, CONFIG,
# GENERATOR, WITH_MUJOCO (ON when the build tree has the MuJoCo adapter). Fails (non-zero exit)
# with a message naming the step that went wrong.
#  (a) cmake --install into a fresh prefix;
#  (b) a consumer project with find_package(cpwalk [COMPONENTS mujoco]) builds and runs a
#      controller cycle (and half a second of the full robot on the installed model);
#  (c) the same consumer source compiled with only `pkg-config --cflags --libs cpwalk`;
#  (d) a program run from PREFIX/bin finds the installed data (PREFIX/share/cpwalk) first;
#  (e) the installed CLI runs, and the data files are there.
cmake_minimum_required(VERSION 3.20)
foreach(v BUILD_DIR WORK_DIR CONSUMER_SOURCE_DIR CXX_COMPILER)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "packaging_test.cmake: ${v} is not set")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${prefix} ${consumer_build})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run_step name)
  message(STATUS "packaging: ${name}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message("${out}")
    message(FATAL_ERROR "packaging: step '${name}' failed (exit ${rc}): ${ARGN}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# (a) install the build tree into the prefix
run_step("install into ${prefix}"
  ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${CONFIG})

# (b) configure and build the consumer against the installed package only
set(gen_args)
if(GENERATOR)
  set(gen_args -G ${GENERATOR})
endif()
run_step("configure consumer"
  ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${consumer_build} ${gen_args}
    -DCMAKE_BUILD_TYPE=${CONFIG}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    -DCPWALK_EXPECTED_PREFIX=${prefix}
    -DCPWALK_EXPECT_MUJOCO=${WITH_MUJOCO})
run_step("build consumer" ${CMAKE_COMMAND} --build ${consumer_build} --config ${CONFIG})

# (c) run it (LD_LIBRARY_PATH in case the library was built shared)
set(libpath "${prefix}/lib:${prefix}/lib64:$ENV{LD_LIBRARY_PATH}")
set(exe ${consumer_build}/cpwalk_consumer)
if(NOT EXISTS ${exe} AND EXISTS ${consumer_build}/${CONFIG}/cpwalk_consumer)
  set(exe ${consumer_build}/${CONFIG}/cpwalk_consumer)
endif()
run_step("run consumer" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libpath} ${exe})
message(STATUS "${step_output}")

if(WITH_MUJOCO)
  run_step("run the MuJoCo consumer on the installed model"
    ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libpath} ${consumer_build}/cpwalk_consumer_mujoco
      ${prefix}/share/cpwalk/models/icub_like/icub_like.xml)
  message(STATUS "${step_output}")
endif()

# (c) the consumer again, with pkg-config only (no CMake package)
find_program(PKG_CONFIG pkg-config)
if(NOT PKG_CONFIG)
  message(FATAL_ERROR "packaging: pkg-config not found (scripts/install_deps.sh installs it)")
endif()
set(pc_env PKG_CONFIG_PATH=${prefix}/lib/pkgconfig:${prefix}/lib64/pkgconfig)
run_step("pkg-config --cflags --libs cpwalk"
  ${CMAKE_COMMAND} -E env ${pc_env} ${PKG_CONFIG} --cflags --libs cpwalk)
string(STRIP "${step_output}" pc_flags)
string(FIND "${pc_flags}" "-I${prefix}/" pc_pos)
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
if(pc_pos LESS 0)
  message(FATAL_ERROR "packaging: pkg-config flags do not point into ${prefix}: ${pc_flags}")
endif()
set(pc_exe ${WORK_DIR}/cpwalk_consumer_pkgconfig)
run_step("compile the consumer with pkg-config flags"
  ${CXX_COMPILER} -O1 ${CONSUMER_SOURCE_DIR}/main.cpp -o ${pc_exe} ${pc_flags})
run_step("run the pkg-config consumer" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libpath} ${pc_exe})

# (d) from PREFIX/bin, the installed data come first (not the source tree this was built from)
file(COPY ${pc_exe} DESTINATION ${prefix}/bin)
run_step("data lookup from ${prefix}/bin"
  ${CMAKE_COMMAND} -E env --unset=CPWALK_DATA_DIR LD_LIBRARY_PATH=${libpath}
    ${prefix}/bin/cpwalk_consumer_pkgconfig --data-file models/icub_like/icub_like.xml)
string(STRIP "${step_output}" found_model)
file(REAL_PATH "${prefix}" real_prefix)
if(NOT found_model STREQUAL "${real_prefix}/share/cpwalk/models/icub_like/icub_like.xml")
  message(FATAL_ERROR "packaging: an installed program found the model at '${found_model}', "
                      "expected ${real_prefix}/share/cpwalk/models/icub_like/icub_like.xml")
endif()
file(REMOVE ${prefix}/bin/cpwalk_consumer_pkgconfig)

# (e) the installed CLI runs, and the data files are there
run_step("installed bin/cpwalk --help"
  ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libpath} ${prefix}/bin/cpwalk --help)
if(NOT step_output MATCHES "run")
  message(FATAL_ERROR "packaging: bin/cpwalk --help does not mention the 'run' subcommand:\n"
                      "${step_output}")
endif()
foreach(f share/cpwalk/scenarios/table1.yaml share/cpwalk/python/cpwalk/plot.py
          share/cpwalk/python/cpwalk/sweep_plot.py share/cpwalk/python/cpwalk/columns.py
          share/cpwalk/scenarios/sweep/default.yaml
          share/cpwalk/models/icub_like/icub_like.xml share/cpwalk/models/icub_like/robot.yaml
          share/cpwalk/models/robots.yaml share/cpwalk/models/icub/model.xml
          share/cpwalk/models/icub/robot.yaml share/cpwalk/models/icub/controller.yaml
          share/cpwalk/models/h1_2_like/h1_2_like.xml share/cpwalk/models/h1_2_like/robot.yaml
          share/cpwalk/models/h1_2_like/controller.yaml share/cpwalk/models/h1_2_like/overrides.yaml
          include/cpwalk/controller/walking_controller.hpp include/cpwalk/io/data_paths.hpp
          lib/pkgconfig/cpwalk.pc lib/cmake/cpwalk/cpwalkConfig.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "packaging: ${prefix}/${f} was not installed")
  endif()
endforeach()
message(STATUS "packaging: OK")
