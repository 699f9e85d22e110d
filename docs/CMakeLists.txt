# The API reference (docs/api.md): Doxygen over the public headers, warning-free.
#
# This file has two roles:
#   * added by the top-level CMakeLists.txt: the `docs` target and the `api_docs` test;
#   * run as a script (cmake -P docs/CMakeLists.txt -D...; the CMAKE_SCRIPT_MODE_FILE branch
#     below), it is the test itself, and what the `docs` target runs: it runs Doxygen into the
#     build tree and fails on any warning or on a public header without a documented file block.

if(CMAKE_SCRIPT_MODE_FILE)
  # ---- the api_docs test (script mode) ----
  # Inputs (-D): CPWALK_SOURCE_DIR, CPWALK_DOXYGEN (the executable or ...-NOTFOUND),
  # CPWALK_DOXYGEN_OUT (output directory, emptied first), CPWALK_VERSION.
  if(NOT CPWALK_DOXYGEN)
    message(FATAL_ERROR "api_docs: doxygen was not found when cmake configured this build tree. "
                        "Install it with `bash scripts/install_deps.sh`, then re-run cmake.")
  endif()
  file(REMOVE_RECURSE "${CPWALK_DOXYGEN_OUT}")
  file(MAKE_DIRECTORY "${CPWALK_DOXYGEN_OUT}")
  set(ENV{CPWALK_DOXYGEN_OUT} "${CPWALK_DOXYGEN_OUT}")
  set(ENV{CPWALK_VERSION} "${CPWALK_VERSION}")
  execute_process(COMMAND "${CPWALK_DOXYGEN}" docs/Doxyfile
                  WORKING_DIRECTORY "${CPWALK_SOURCE_DIR}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(log "${CPWALK_DOXYGEN_OUT}/warnings.log")
  set(warnings "")
  if(EXISTS "${log}")
    file(READ "${log}" warnings)
  endif()
  string(STRIP "${warnings}" warnings)
  set(failed FALSE)
  if(NOT rc EQUAL 0 OR NOT warnings STREQUAL "")
    # Reported now; the header check below still runs, so that one run lists every problem.
    message(SEND_ERROR "api_docs: doxygen failed (exit status ${rc}) or warned; every warning "
                       "is an error. Warnings (${log}):\n${warnings}\n${out}${err}")
    set(failed TRUE)
  endif()

  # Every public header must be in the reference: a file compound in the XML output whose own
  # brief description (the @file block's) is not empty.
  file(GLOB_RECURSE headers RELATIVE "${CPWALK_SOURCE_DIR}"
       "${CPWALK_SOURCE_DIR}/include/cpwalk/*.hpp"
       "${CPWALK_SOURCE_DIR}/sim/mujoco/include/cpwalk/*.hpp")
  list(LENGTH headers n_headers)
  if(n_headers EQUAL 0)
    message(FATAL_ERROR "api_docs: no public header found under ${CPWALK_SOURCE_DIR}")
  endif()
  # location file="cpwalk/..." (STRIP_FROM_PATH) -> brief found
  file(GLOB file_xmls "${CPWALK_DOXYGEN_OUT}/xml/*_8hpp.xml")
  set(documented "")
  foreach(xml IN LISTS file_xmls)
    file(READ "${xml}" text)
    if(NOT text MATCHES "<compounddef [^>]*kind=\"file\"")
      continue()
    endif()
    # The compound's own <briefdescription> and <location> follow all of its members' ones.
    string(FIND "${text}" "<briefdescription>" b REVERSE)
    string(FIND "${text}" "</briefdescription>" e REVERSE)
    string(FIND "${text}" "<location file=\"" l REVERSE)
    if(b LESS 0 OR e LESS b OR l LESS e)
      continue()
    endif()
    math(EXPR b "${b} + 18")
    math(EXPR len "${e} - ${b}")
    string(SUBSTRING "${text}" ${b} ${len} brief)
    string(REGEX REPLACE "<[^>]*>" "" brief "${brief}")
    string(STRIP "${brief}" brief)
    math(EXPR l "${l} + 16")
    string(SUBSTRING "${text}" ${l} -1 location)
    string(REGEX REPLACE "\".*" "" location "${location}")
    if(NOT brief STREQUAL "")
      list(APPEND documented "${location}")
    endif()
  endforeach()
  set(missing "")
  foreach(h IN LISTS headers)
    string(REGEX REPLACE "^(sim/mujoco/)?include/" "" name "${h}")
    list(FIND documented "${name}" found)
    if(found LESS 0)
      list(APPEND missing "${h}")
    endif()
  endforeach()
  if(missing)
    list(JOIN missing "\n  " missing)
    message(FATAL_ERROR "api_docs: public headers missing from the reference or without a "
                        "`/// @file` block with a brief description:\n  ${missing}")
  endif()
  if(failed)
    message(FATAL_ERROR "api_docs: failed (see the warnings above)")
  endif()
  list(LENGTH documented n_documented)
  message(STATUS "api_docs: 0 warnings; ${n_headers} public headers documented "
                 "(${n_documented} file compounds); HTML in ${CPWALK_DOXYGEN_OUT}/html")
  return()
endif()

# ---- configure time ----
find_program(DOXYGEN_EXECUTABLE doxygen)

if(DOXYGEN_EXECUTABLE)
  # cmake --build build --target docs  ->  build/docs/api/html/index.html. The same run and
  # checks as the api_docs test (so it fails, listing them, on any warning), another directory.
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -DCPWALK_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DCPWALK_DOXYGEN=${DOXYGEN_EXECUTABLE}
            -DCPWALK_DOXYGEN_OUT=${CMAKE_CURRENT_BINARY_DIR}/api
            -DCPWALK_VERSION=${PROJECT_VERSION}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt
    COMMENT "Doxygen: API reference (fails on any warning)"
    VERBATIM)
else()
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E echo
            "docs: doxygen was not found; run `bash scripts/install_deps.sh`, then re-run cmake"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
endif()

if(CPWALK_BUILD_TESTS)
  # Without doxygen the test is still registered, and fails telling how to install it.
  add_test(NAME api_docs
    COMMAND ${CMAKE_COMMAND} -DCPWALK_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DCPWALK_DOXYGEN=${DOXYGEN_EXECUTABLE}
            -DCPWALK_DOXYGEN_OUT=${CMAKE_CURRENT_BINARY_DIR}/api_test
            -DCPWALK_VERSION=${PROJECT_VERSION}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
  set_tests_properties(api_docs PROPERTIES LABELS docs)
endif()
