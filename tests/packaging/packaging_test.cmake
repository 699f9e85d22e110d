# Run with cmake -P; variables: BUILD_DIR, WORK_DIR, CONSUMER_SOURCE_DIR, CXX_COMPILER, CONFIG,
# GENERATOR. Fails (non-zero exit) with a message naming the step that went wrong.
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
    -DCPWALK_EXPECTED_PREFIX=${prefix})
run_step("build consumer" ${CMAKE_COMMAND} --build ${consumer_build} --config ${CONFIG})

# (c) run it (LD_LIBRARY_PATH in case the library was built shared)
set(libpath "${prefix}/lib:${prefix}/lib64:$ENV{LD_LIBRARY_PATH}")
set(exe ${consumer_build}/cpwalk_consumer)
if(NOT EXISTS ${exe} AND EXISTS ${consumer_build}/${CONFIG}/cpwalk_consumer)
  set(exe ${consumer_build}/${CONFIG}/cpwalk_consumer)
endif()
run_step("run consumer" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libpath} ${exe})
message(STATUS "${step_output}")

# (d) the installed CLI runs, and the data files are there
run_step("installed bin/cpwalk --help"
  ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libpath} ${prefix}/bin/cpwalk --help)
if(NOT step_output MATCHES "run")
  message(FATAL_ERROR "packaging: bin/cpwalk --help does not mention the 'run' subcommand:\n"
                      "${step_output}")
endif()
foreach(f share/cpwalk/scenarios/table1.yaml share/cpwalk/python/cpwalk/plot.py
          include/cpwalk/controller/walking_controller.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "packaging: ${prefix}/${f} was not installed")
  endif()
endforeach()
message(STATUS "packaging: OK")
