cmake_minimum_required(VERSION 3.18)
project(hopper VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static layers also go into the Python module

option(HOPPER_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HOPPER_BUILD_BENCH "Build the Google Benchmark programs" ON)
# libFuzzer targets for the input readers (docs/fuzzing.md): a clang tree of its own, every
# library instrumented for coverage, ASan and UBSan. Not part of the default build.
option(HOPPER_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(HOPPER_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HOPPER_BUILD_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
option(HOPPER_BUILD_PYTHON "Build the Python module (when pybind11, Python and NumPy are found)" ON)

# ccache, when present, makes rebuilds across build trees cheap; it changes no output.
find_program(HOPPER_CCACHE ccache)
if(HOPPER_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HOPPER_CCACHE})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.71 REQUIRED)
find_package(NLopt REQUIRED)
find_package(Pagmo REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# MPI is optional (docs/architecture.md, "Layers"): with it the CLI distributes sweeps and basin grids
# over ranks (target hopper_mpi, src/experiments/mpi/); the library layers never need it.
option(HOPPER_WITH_MPI "Build MPI support into the CLI when an MPI is found" ON)
if(HOPPER_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

include(GNUInstallDirs)
set(HOPPER_WARNINGS -Wall -Wextra -Wshadow)

# Version stamp: project version plus the git commit, refreshed at every build.
set(HOPPER_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
set(HOPPER_VERSION_HEADER ${HOPPER_GENERATED_DIR}/hopper/version.hpp)
add_custom_target(hopper_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT_FILE=${HOPPER_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version_stamp.cmake
  BYPRODUCTS ${HOPPER_VERSION_HEADER} COMMENT "version stamp")

# One static library per layer (docs/architecture.md, "Layers"); dependencies point one way:
#   model <- {activation, analysis} <- optim <- experiments (analysis sees only model).
# A layer's sources are src/<layer>/*.cpp, its public headers include/hopper/<layer>/*.hpp.
function(hopper_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(hopper_${name} STATIC ${L_SOURCES})
  add_library(hopper::${name} ALIAS hopper_${name})
  set_target_properties(hopper_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(hopper_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${HOPPER_GENERATED_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(hopper_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  target_compile_options(hopper_${name} PRIVATE ${HOPPER_WARNINGS})
  add_dependencies(hopper_${name} hopper_version_stamp)
endfunction()

file(GLOB HOPPER_MODEL_SOURCES CONFIGURE_DEPENDS src/common/*.cpp src/model/*.cpp)
file(GLOB HOPPER_ACTIVATION_SOURCES CONFIGURE_DEPENDS src/activation/*.cpp)
file(GLOB HOPPER_ANALYSIS_SOURCES CONFIGURE_DEPENDS src/analysis/*.cpp)
file(GLOB HOPPER_OPTIM_SOURCES CONFIGURE_DEPENDS src/optim/*.cpp)
file(GLOB HOPPER_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS src/experiments/*.cpp)

hopper_layer(model SOURCES ${HOPPER_MODEL_SOURCES}
             PUBLIC Boost::boost Eigen3::Eigen nlohmann_json::nlohmann_json)
hopper_layer(activation SOURCES ${HOPPER_ACTIVATION_SOURCES} PUBLIC hopper_model)
# analysis needs only the Activation interface of model; optim builds concrete profiles.
# The validated apex map's exp is MPFR's (analysis/interval.hpp): mpfr and gmp, private.
find_library(HOPPER_MPFR_LIBRARY mpfr REQUIRED)
find_library(HOPPER_GMP_LIBRARY gmp REQUIRED)
hopper_layer(analysis SOURCES ${HOPPER_ANALYSIS_SOURCES}
             PUBLIC hopper_model
             PRIVATE Threads::Threads ${HOPPER_MPFR_LIBRARY} ${HOPPER_GMP_LIBRARY})
# Interval arithmetic runs under directed rounding: these sources must not have the compiler
# assume round-to-nearest (constant folding, reordering across fesetround). Kept out of unity
# translation units so that the flag stays on them alone.
set(HOPPER_ROUNDING_SOURCES src/analysis/interval.cpp src/analysis/stance_taylor.cpp
    src/analysis/activation_pieces.cpp src/analysis/apex_enclosure.cpp tests/test_enclosure.cpp)
set_source_files_properties(${HOPPER_ROUNDING_SOURCES} PROPERTIES
  COMPILE_OPTIONS "-frounding-math" SKIP_UNITY_BUILD_INCLUSION ON)
hopper_layer(optim SOURCES ${HOPPER_OPTIM_SOURCES}
             PUBLIC hopper_analysis hopper_activation
             PRIVATE Pagmo::pagmo NLopt::nlopt Threads::Threads)
hopper_layer(experiments SOURCES ${HOPPER_EXPERIMENTS_SOURCES} PUBLIC hopper_optim)
# Where the committed baselines and fronts are looked up (data_dirs.hpp): the installed share
# and this source tree. On this one file, so a new prefix recompiles nothing else.
set_source_files_properties(src/experiments/data_dirs.cpp PROPERTIES
  COMPILE_DEFINITIONS "HOPPER_INSTALL_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}/hopper\";HOPPER_SOURCE_RESULTS=\"${CMAKE_SOURCE_DIR}/results\""
  SKIP_UNITY_BUILD_INCLUSION ON)

# hopper::hopper: everything, for consumers that do not care about the layers.
add_library(hopper_all INTERFACE)
add_library(hopper::hopper ALIAS hopper_all)
set_target_properties(hopper_all PROPERTIES EXPORT_NAME hopper)
target_link_libraries(hopper_all INTERFACE hopper_experiments)

# The command line.
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
file(GLOB HOPPER_APP_SOURCES CONFIGURE_DEPENDS apps/*.cpp)
list(REMOVE_ITEM HOPPER_APP_SOURCES ${CMAKE_SOURCE_DIR}/apps/main.cpp)
# Two executables (docs/performance.md "Start-up"): pagmo's shared library alone costs ~30 ms
# and ~35 MB at load, before main. `hopper` holds every command that needs no GA and is
# linked --as-needed, so it never loads libpagmo; the commands below reach genetic_search.o
# (directly or via baselines/sweep/figure_set) and live in `hopper-search`, which holds all
# commands and which `hopper` execs for them (apps/main.cpp, kSearchCommands: keep in step).
set(HOPPER_SEARCH_COMMAND_SOURCES
    apps/cmd_baselines.cpp apps/cmd_compare.cpp apps/cmd_continue.cpp apps/cmd_figures.cpp
    apps/cmd_ga.cpp apps/cmd_merge.cpp apps/cmd_sweep.cpp apps/ga_options.cpp)
list(TRANSFORM HOPPER_SEARCH_COMMAND_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/)
list(REMOVE_ITEM HOPPER_APP_SOURCES ${HOPPER_SEARCH_COMMAND_SOURCES})
# distribution.cpp picks the scheduler: with MPI in hopper-search only. `hopper` itself links
# no MPI (~2.5 ms and 5 MB per start); started by an MPI launcher it execs hopper-search.
list(REMOVE_ITEM HOPPER_APP_SOURCES ${CMAKE_SOURCE_DIR}/apps/distribution.cpp)
add_library(hopper_cli_core OBJECT ${HOPPER_APP_SOURCES})
target_link_libraries(hopper_cli_core PUBLIC hopper::hopper CLI11::CLI11 spdlog::spdlog)
add_executable(hopper apps/main.cpp apps/distribution.cpp)
target_compile_definitions(hopper PRIVATE HOPPER_DELEGATE_SEARCH=1)
target_link_options(hopper PRIVATE -Wl,--as-needed)
add_executable(hopper-search apps/main.cpp apps/distribution.cpp ${HOPPER_SEARCH_COMMAND_SOURCES})
add_dependencies(hopper hopper-search)  # building `hopper` builds the pair
foreach(t hopper_cli_core hopper hopper-search)
  target_compile_options(${t} PRIVATE ${HOPPER_WARNINGS})
endforeach()
foreach(t hopper hopper-search)
  target_link_libraries(${t} PRIVATE hopper_cli_core hopper::hopper CLI11::CLI11 spdlog::spdlog)
endforeach()
if(MPI_CXX_FOUND)
  # Not a layer and not installed: the MPI scheduler is the CLI's (algorithms only describe their work items; where they run is the front end's choice).
  add_library(hopper_mpi STATIC src/experiments/mpi/mpi_scheduler.cpp)
  target_link_libraries(hopper_mpi PUBLIC hopper_experiments PRIVATE MPI::MPI_CXX Threads::Threads)
  target_compile_options(hopper_mpi PRIVATE ${HOPPER_WARNINGS})
  target_link_libraries(hopper-search PRIVATE hopper_mpi)
  target_compile_definitions(hopper-search PRIVATE HOPPER_WITH_MPI=1)
  message(STATUS "hopper: MPI support on (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "hopper: MPI not found, the CLI runs sweeps on threads only")
endif()

# Package: `find_package(hopper)` then `target_link_libraries(app PRIVATE hopper::hopper)`.
include(CMakePackageConfigHelpers)
set(HOPPER_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hopper)
install(TARGETS hopper_model hopper_activation hopper_analysis hopper_optim hopper_experiments
                hopper_all EXPORT hopperTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hopper hopper-search RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hopper DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The committed baselines and fronts, found by every command wherever it runs (data_dirs.hpp).
install(DIRECTORY results/activations results/fronts DESTINATION ${CMAKE_INSTALL_DATADIR}/hopper)
install(FILES ${HOPPER_VERSION_HEADER} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hopper)
install(EXPORT hopperTargets NAMESPACE hopper:: DESTINATION ${HOPPER_CMAKE_DIR})
configure_package_config_file(cmake/hopperConfig.cmake.in
  ${CMAKE_BINARY_DIR}/hopperConfig.cmake INSTALL_DESTINATION ${HOPPER_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hopperConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hopperConfig.cmake ${CMAKE_BINARY_DIR}/hopperConfigVersion.cmake
        DESTINATION ${HOPPER_CMAKE_DIR})

# The Python module `hopper` (python/): built into build/python when pybind11, the Python
# development files and NumPy are found for the interpreter (Debian's /usr/bin/python3 by
# default: the `python3` on PATH may be another interpreter without NumPy).
if(HOPPER_BUILD_TESTS)
  enable_testing()
endif()
if(HOPPER_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(HOPPER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # The command-line tests drive the binary only (no library): a tree of its own, e.g. the
  # sanitizer build (cmake/sanitize_test.cmake), needs just `hopper` and `hopper_cli_tests`.
  set(HOPPER_CLI_TEST_SOURCES ${CMAKE_SOURCE_DIR}/tests/test_cli.cpp
                              ${CMAKE_SOURCE_DIR}/tests/test_hostile.cpp)
  file(GLOB HOPPER_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  list(REMOVE_ITEM HOPPER_TEST_SOURCES ${HOPPER_CLI_TEST_SOURCES})
  add_executable(hopper_tests ${HOPPER_TEST_SOURCES})
  target_link_libraries(hopper_tests PRIVATE hopper::hopper GTest::gtest GTest::gtest_main
                        ${HOPPER_MPFR_LIBRARY} ${HOPPER_GMP_LIBRARY})
  # The lane kernels' headers are the model layer's internals (src/model, not installed);
  # their tests read them from there.
  target_include_directories(hopper_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
  add_executable(hopper_cli_tests ${HOPPER_CLI_TEST_SOURCES})
  target_link_libraries(hopper_cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest
                        GTest::gtest_main)
  if(NOT CMAKE_UNITY_BUILD)
    # One object per source: `hopper` then pulls no GA code, hence no libpagmo (a unity TU of
    # a layer, as in the sanitizer tree, bundles genetic_search.cpp with what hopper needs).
    target_compile_definitions(hopper_cli_tests PRIVATE HOPPER_CLI_LEAN=1)
  endif()
  foreach(t hopper_tests hopper_cli_tests)
    target_compile_options(${t} PRIVATE ${HOPPER_WARNINGS})
    target_compile_definitions(${t} PRIVATE HOPPER_CLI_PATH="$<TARGET_FILE:hopper>"
                               HOPPER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    if(MPI_CXX_FOUND)
      target_compile_definitions(${t} PRIVATE HOPPER_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    endif()
    add_dependencies(${t} hopper)
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
  include(cmake/project_tests.cmake)
endif()

if(HOPPER_BUILD_FUZZ)
  foreach(target config profile activation_csv)
    add_executable(fuzz_${target} tests/fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE hopper_activation)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(HOPPER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB HOPPER_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  add_executable(hopper_bench ${HOPPER_BENCH_SOURCES})
  target_link_libraries(hopper_bench PRIVATE hopper::hopper benchmark::benchmark
                        benchmark::benchmark_main)
endif()
