# Tests of the project as a whole (not GoogleTest): the installed package builds a consumer
# project, every source follows the checked-in .clang-format, and the CLI/hostile-input tests
# pass under AddressSanitizer + UndefinedBehaviorSanitizer.

# cmake --install into a scratch prefix, then configure, build and run tests/consumer.
add_test(NAME package.consumer_builds_against_install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/consumer_test -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_SOURCE_DIR}/cmake/consumer_test.cmake)
set_tests_properties(package.consumer_builds_against_install PROPERTIES TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "floquet 0\\.7486")

# clang-format --dry-run -Werror over every tracked C++ file (skipped without clang-format).
find_program(HOPPER_CLANG_FORMAT NAMES clang-format clang-format-14)
add_test(NAME format.clang_format_clean
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/checks/check_format.sh ${HOPPER_CLANG_FORMAT}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(format.clang_format_clean PROPERTIES SKIP_RETURN_CODE 77)

# The sanitizer job (cmake/sanitize_test.cmake): its own tree ${CMAKE_BINARY_DIR}/asan with
# -fsanitize=address,undefined, building only `hopper` and hopper_cli_tests, then running
# test_cli.cpp and test_hostile.cpp there. Label `sanitize`: `ctest -L sanitize` runs it alone,
# `ctest -LE sanitize` skips it. The inner tree does not define it again.
option(HOPPER_SANITIZE_TEST "Add the ASan/UBSan run of the CLI tests to ctest" ON)
if(HOPPER_SANITIZE_TEST)
  include(ProcessorCount)
  ProcessorCount(HOPPER_JOBS)
  if(HOPPER_JOBS EQUAL 0)
    set(HOPPER_JOBS 2)
  endif()
  add_test(NAME sanitize.cli_and_hostile_tests_asan_ubsan
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/asan -DGENERATOR=${CMAKE_GENERATOR}
                   -DJOBS=${HOPPER_JOBS} -P ${CMAKE_SOURCE_DIR}/cmake/sanitize_test.cmake)
  # The tree is built with the rest (`cmake --build build`, hence scripts/setup.sh): the
  # README's test command then only runs tests (~4 min on 2 cores after the main job, where a
  # cold sanitizer build inside ctest made it ~9). The ctest job rebuilds it incrementally.
  add_custom_target(sanitizer_tree ALL
                    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                            -DWORK_DIR=${CMAKE_BINARY_DIR}/asan -DGENERATOR=${CMAKE_GENERATOR}
                            -DJOBS=${HOPPER_JOBS} -DMODE=build
                            -P ${CMAKE_SOURCE_DIR}/cmake/sanitize_test.cmake
                    COMMENT "sanitizer tree build/asan (ASan + UBSan: hopper, hopper_cli_tests)"
                    VERBATIM)
  # COST: the longest test starts first, also on a fresh clone with no timing record of its
  # own (ctest would otherwise start it in declaration order, late, and wait for it alone).
  set_tests_properties(sanitize.cli_and_hostile_tests_asan_ubsan PROPERTIES
                       LABELS sanitize TIMEOUT 3600 COST 100000)
endif()
# The README's tables are generated from results/ (scripts/generators/update_readme.py): fail when the
# committed README and the committed results disagree.
find_program(HOPPER_PYTHON_FOR_SCRIPTS NAMES python3)
if(HOPPER_PYTHON_FOR_SCRIPTS)
  add_test(NAME docs.readme_tables_match_results
           COMMAND ${HOPPER_PYTHON_FOR_SCRIPTS} ${CMAKE_SOURCE_DIR}/scripts/generators/update_readme.py --check)
endif()

# Library layers include only layers below them (no include cycle between src/ folders), and
# the front ends only the request layer (experiments/, common/); the self-test shows on a copy
# of the tree that the check fails on a front end including model/ or analysis/.
add_test(NAME layers.include_only_lower_layers COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/checks/check_layers.sh)
add_test(NAME layers.check_catches_a_front_end_reaching_past_requests
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/checks/check_layers_selftest.sh)

# The SLURM job-array workflow of examples/slurm/ on a throwaway one-node cluster on localhost
# (scripts/slurm_test.sh): an array of 4 shards and a merge job that depends on it, compared
# byte for byte with the same sweep in one process. Skipped (77, with the reason) unless run
# as root with slurm-wlm and munge installed. Label `slurm`: `ctest -L slurm` runs it alone.
add_test(NAME slurm.job_array_sweep_matches_one_process
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/slurm_test.sh $<TARGET_FILE_DIR:hopper>)
set_tests_properties(slurm.job_array_sweep_matches_one_process PROPERTIES
                     SKIP_RETURN_CODE 77 LABELS slurm TIMEOUT 300)

# Every fenced shell block of README.md and docs/*.md runs in a scratch folder
# (scripts/checks/run_docs.py); a long one carries <!-- docs-run: skip, REASON -->. The blocks use
# the Python module (with matplotlib) and hopper_bench (target defined later, hence the option).
if(TARGET hopper_python AND HOPPER_BUILD_BENCH)
  add_test(NAME docs.fenced_commands_run
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/checks/run_docs.py
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(docs.fenced_commands_run PROPERTIES LABELS docs TIMEOUT 600)
  # docs/python.md's >>> examples as a doctest, run as the python.test_* suites are.
  add_test(NAME docs.python_md_doctest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --doctest-glob=python.md ${CMAKE_SOURCE_DIR}/docs
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(docs.python_md_doctest PROPERTIES LABELS docs TIMEOUT 120 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
endif()
