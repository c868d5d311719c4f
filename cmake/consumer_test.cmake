# Installs the build tree into WORK_DIR/prefix and builds tests/consumer against it, as a
# user of the package would; then runs the consumer (it prints the Hill-Hill floquet).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/build
                        -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "building the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message("${out}")
if(rc)
  message(FATAL_ERROR "the consumer exited with ${rc}")
endif()

# The installed CLI from an empty folder outside the repository: it must find the installed
# baselines (share/hopper, before the source tree it was built from), score them exactly as
# results/table2.json records, and write nothing into the folder it ran in.
set(empty ${WORK_DIR}/empty)
file(MAKE_DIRECTORY ${empty})
execute_process(COMMAND ${WORK_DIR}/prefix/bin/hopper compare --systems hill-hill
                        --controllers asym --no-lim --no-files --json -q
                WORKING_DIRECTORY ${empty}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "installed `hopper compare` from an empty folder failed (${rc}):\n${err}")
endif()
string(JSON dir GET "${out}" options activations_dir)
if(NOT dir STREQUAL "${WORK_DIR}/prefix/share/hopper/activations")
  message(FATAL_ERROR "installed hopper read the baselines from '${dir}', not the installed share")
endif()
string(JSON installed_ph GET "${out}" controllers 0 measures P_H value)
file(READ ${SOURCE_DIR}/results/table2.json table)
string(JSON n LENGTH "${table}" controllers)
math(EXPR last "${n} - 1")
set(committed_ph "")
foreach(i RANGE ${last})
  string(JSON sys GET "${table}" controllers ${i} system)
  string(JSON ctl GET "${table}" controllers ${i} controller)
  if(sys STREQUAL "hill-hill" AND ctl STREQUAL "asymmetric")
    string(JSON committed_ph GET "${table}" controllers ${i} measures P_H value)
  endif()
endforeach()
if(NOT installed_ph STREQUAL committed_ph)
  message(FATAL_ERROR "installed hopper: P_H ${installed_ph}, results/table2.json: ${committed_ph}")
endif()
file(GLOB left ${empty}/*)
if(left)
  message(FATAL_ERROR "installed hopper wrote into the folder it ran in: ${left}")
endif()
message("installed hopper from an empty folder: ${dir}, Hill-Hill a_H P_H ${installed_ph}")
