cmake_minimum_required(VERSION 3.18)
project(hopper VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HOPPER_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HOPPER_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.71 REQUIRED)
find_package(NLopt REQUIRED)
find_package(Pagmo REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# Version stamp: project version plus the git commit, refreshed at every build.
set(HOPPER_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/hopper/version.hpp)
add_custom_target(hopper_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT_FILE=${HOPPER_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version_stamp.cmake
  BYPRODUCTS ${HOPPER_VERSION_HEADER} COMMENT "version stamp")

# One library with every source folder; new files are picked up on the next configure.
file(GLOB_RECURSE HOPPER_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/src/model/*.cpp ${CMAKE_SOURCE_DIR}/src/activation/*.cpp
     ${CMAKE_SOURCE_DIR}/src/analysis/*.cpp ${CMAKE_SOURCE_DIR}/src/optim/*.cpp
     ${CMAKE_SOURCE_DIR}/src/common/*.cpp)
add_library(hopper_core STATIC ${HOPPER_CORE_SOURCES})
target_include_directories(hopper_core PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(hopper_core PUBLIC Eigen3::Eigen Boost::boost NLopt::nlopt Pagmo::pagmo
                      spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(hopper_core PRIVATE -Wall -Wextra)
add_dependencies(hopper_core hopper_version_stamp)

file(GLOB HOPPER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.cpp)
add_executable(hopper ${HOPPER_APP_SOURCES})
target_link_libraries(hopper PRIVATE hopper_core CLI11::CLI11)
target_compile_options(hopper PRIVATE -Wall -Wextra)

if(HOPPER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB HOPPER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(hopper_tests ${HOPPER_TEST_SOURCES})
  target_link_libraries(hopper_tests PRIVATE hopper_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(hopper_tests PRIVATE HOPPER_CLI_PATH="$<TARGET_FILE:hopper>"
                             HOPPER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(hopper_tests hopper)
  gtest_discover_tests(hopper_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

if(HOPPER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB HOPPER_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  add_executable(hopper_bench ${HOPPER_BENCH_SOURCES})
  target_link_libraries(hopper_bench PRIVATE hopper_core benchmark::benchmark benchmark::benchmark_main)
endif()
