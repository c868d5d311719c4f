# Writes the version header with the current git commit (and "-dirty" for local changes).
# Run at every build so results/ files name the commit that produced them; the header is
# rewritten only when its content changes, so nothing recompiles needlessly. Changes under
# results/ do not make a build dirty: they are the tool's outputs (the main job rewrites
# them), not its code, and a stamp that counted them would mark every later build dirty.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE HOPPER_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HOPPER_GIT_COMMIT)
  set(HOPPER_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no -- . ":(exclude)results"
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(dirty)
    set(HOPPER_GIT_COMMIT "${HOPPER_GIT_COMMIT}-dirty")
  endif()
endif()
configure_file(${SOURCE_DIR}/cmake/version.hpp.in ${OUTPUT_FILE}.new @ONLY)
file(READ ${OUTPUT_FILE}.new new_content)
if(EXISTS ${OUTPUT_FILE})
  file(READ ${OUTPUT_FILE} old_content)
else()
  set(old_content "")
endif()
if(NOT new_content STREQUAL old_content)
  file(RENAME ${OUTPUT_FILE}.new ${OUTPUT_FILE})
else()
  file(REMOVE ${OUTPUT_FILE}.new)
endif()
