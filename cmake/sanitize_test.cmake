# The sanitizer job (ctest label `sanitize`, part of every `ctest --test-dir build`): a second
# tree WORK_DIR built with AddressSanitizer + UndefinedBehaviorSanitizer (-O0, frame
# pointers), only the targets it needs -- the `hopper` CLI (with the libraries it links) and
# hopper_cli_tests -- then the CLI and hostile-input tests run against that instrumented CLI.
# Any sanitizer report fails the run: it exits the child with 86 and adds stderr lines, which
# the tests' exit-code and one-line assertions catch; the test binary itself is instrumented
# too. Every target builds as unity TUs (16 sources each): the heavy Boost/pagmo/CLI11/JSON
# headers are parsed and their templates instantiated once per batch, not once per file --
# the 26 command-line sources alone took ~25 s each at -O0 with the sanitizers. Ninja (when
# present) builds the layers side by side where make builds one target after another; on 2
# cores the cold build went from ~8 to ~4.4 min (docs/robustness.md, "The sanitizer job").
# -O0 rather than -O1: the cold build is what a fresh clone pays, and -O1 costs more to
# build than it saves in the instrumented tests.
# Incremental: a second run only rebuilds what changed (and ccache serves the rest).
find_program(NINJA_PROGRAM ninja)
if(NINJA_PROGRAM)
  set(GENERATOR Ninja)
endif()
# A tree configured with another generator cannot be reconfigured: start it again.
if(EXISTS ${WORK_DIR}/CMakeCache.txt)
  file(STRINGS ${WORK_DIR}/CMakeCache.txt cached REGEX "^CMAKE_GENERATOR:INTERNAL=")
  if(NOT cached STREQUAL "CMAKE_GENERATOR:INTERNAL=${GENERATOR}")
    file(REMOVE_RECURSE ${WORK_DIR})
  endif()
endif()
set(flags "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O0")
# Configured once; later builds regenerate it themselves when a CMakeLists changes.
if(NOT EXISTS ${WORK_DIR}/CMakeCache.txt)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR}
            -DCMAKE_BUILD_TYPE=Sanitize "-DCMAKE_CXX_FLAGS=${flags}"
            "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
            -DHOPPER_BUILD_BENCH=OFF -DHOPPER_BUILD_TESTS=ON -DHOPPER_SANITIZE_TEST=OFF
            -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "configuring the sanitizer tree failed:\n${out}\n${err}")
  endif()
endif()
string(TIMESTAMP t0 "%s")
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR} --target hopper hopper_cli_tests
                        -j ${JOBS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  string(LENGTH "${out}" n)
  math(EXPR start "${n} - 4000")
  if(start LESS 0)
    set(start 0)
  endif()
  string(SUBSTRING "${out}" ${start} -1 tail)
  message(FATAL_ERROR "building the sanitizer tree failed:\n${tail}\n${err}")
endif()
string(TIMESTAMP t1 "%s")
math(EXPR build_s "${t1} - ${t0}")
message("sanitizer build: ${build_s} s")
# MODE build (the `sanitizer_tree` target of the main build, hence of scripts/setup.sh):
# the tree only. The ctest job then finds it built and runs the tests.
if(MODE STREQUAL "build")
  return()
endif()
set(ENV{ASAN_OPTIONS} "detect_leaks=1:exitcode=86:strict_string_checks=1:detect_stack_use_after_return=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1:exitcode=86")
# The instrumented tests in JOBS gtest shards at once (GTEST_TOTAL_SHARDS/GTEST_SHARD_INDEX):
# a -O0 ASan child is CPU-bound, and this job is the suite's longest, so near its end the
# other cores are free. Each shard's output goes to its own file; the job fails if any does.
if(NOT JOBS OR JOBS LESS 1)
  set(JOBS 1)
endif()
# Not under the sanitizers: the rows that stop a long run by a signal or wait for progress
# (ten times slower at -O0 with ASan, half the job's time, and their code paths are the
# short rows' too); they run in the main tree like every other test.
set(heavy "Scratch.ResumeWithoutJournalStartsFreshAndAJournalIsNeverTruncated:BySignal/CompareStopped.*:Scratch.DefaultThreadsFollowTheAffinityMaskAndSlurm:Scratch.BasinKilledLeavesTheOldFile:Scratch.LargeBasinShowsProgressAndStopsOnSigint:Scratch.GaInterruptedWritesNoHistory:Scratch.LongLimShowsProgressAndStopsOnSigterm")
set(script "status=0; pids=''\n")
math(EXPR last "${JOBS} - 1")
foreach(k RANGE ${last})
  string(APPEND script "GTEST_TOTAL_SHARDS=${JOBS} GTEST_SHARD_INDEX=${k} '${WORK_DIR}/hopper_cli_tests' --gtest_brief=1 '--gtest_filter=-${heavy}' >'${WORK_DIR}/shard_${k}.log' 2>&1 & pids=\"$pids $!\"\n")
endforeach()
string(APPEND script "for p in $pids; do wait $p || status=1; done\nexit $status\n")
execute_process(COMMAND sh -c "${script}" RESULT_VARIABLE rc)
set(out "")
foreach(k RANGE ${last})
  file(READ ${WORK_DIR}/shard_${k}.log shard_log)
  string(APPEND out "--- shard ${k} of ${JOBS}\n${shard_log}")
endforeach()
set(err "")
string(TIMESTAMP t2 "%s")
math(EXPR run_s "${t2} - ${t1}")
message("${out}\n${err}\nsanitizer tests: ${run_s} s")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "CLI/hostile tests under ASan+UBSan failed (exit ${rc})")
endif()
