# Installs the build tree into WORK_DIR/prefix and imports the installed Python package from
# <prefix>/SITE_DIR, as a user of `cmake --install` would; prints the Hill-Hill floquet.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(ENV{PYTHONPATH} ${WORK_DIR}/prefix/${SITE_DIR})
execute_process(
  COMMAND ${PYTHON} -c
          "import hopper, os; s = hopper.System('hill', 'hill'); assert os.path.dirname(hopper.__file__).startswith(os.environ['PYTHONPATH']), hopper.__file__; print('floquet', round(hopper.analyze(s, hopper.symmetric(s)['profile'])['floquet'], 4))"
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(rc)
  message(FATAL_ERROR "importing the installed package failed:\n${err}")
endif()
