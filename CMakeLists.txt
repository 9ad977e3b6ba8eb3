# leash: benchmark and evaluation harness for obstacle-avoidant leader following.
# One library per folder (leash::<name>), the `leash` executable at <build>/bin/leash.
cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's VTK config (later issues) fails without it.
project(leash VERSION 0.1.0 LANGUAGES C CXX)

option(LEASH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (UB findings are fatal)" OFF)
option(LEASH_FUZZ "Build the libFuzzer targets of tests/fuzz and instrument every target for them (clang, LEASH_SANITIZE)"
       OFF)
option(LEASH_BUILD_TESTS "Build the GoogleTest suites under tests/" ON)
option(LEASH_BUILD_BENCH "Build the Google Benchmark programs under bench/" ON)
option(LEASH_WERROR "Treat compiler warnings as errors" OFF)
# The real recordings and reproducers some tests read (../shared, beside the clone); a clone elsewhere
# points this at the folder holding datasets/ and reproducers/.
option(LEASH_USE_LLD "Link with lld (Debian's lld, scripts/install_deps.sh) when it is installed" ON)
# The same links several times faster than GNU ld: a link of test_experiments under the sanitizers takes
# about a sixth of the CPU time, and CI links some forty executables in each of its two builds.
if(LEASH_USE_LLD)
  find_program(LEASH_LLD_PROGRAM ld.lld)
  if(LEASH_LLD_PROGRAM)
    add_link_options(-fuse-ld=lld)
  else()
    message(STATUS "ld.lld not found: linking with the compiler's default linker")
  endif()
endif()
set(LEASH_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder of the shared real datasets (datasets/), read by tests; absent: those tests skip")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(LEASH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LEASH_FUZZ=ON needs clang (libFuzzer, -fsanitize=fuzzer); configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT LEASH_SANITIZE)
    message(FATAL_ERROR "LEASH_FUZZ=ON needs LEASH_SANITIZE=ON: the fuzz targets find memory errors and undefined "
                        "behaviour through the sanitizers (whose runtime also serves the coverage hooks)")
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(LeashTargets)
include(LeashExecutable)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

# Build context compiled into the binary (results carry it); the git sha is re-read at run time.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE LEASH_CONFIGURE_GIT_SHA OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)

# Areas in dependency order (core <- algorithms <- baselines; datasets, metrics <- core; experiments wires all).
foreach(area algorithms/core algorithms/aoa algorithms/mapping algorithms/perception algorithms/tracking algorithms/navigation algorithms/pipeline baselines/aoa
             baselines/tracking baselines/navigation
             datasets/recorded datasets/sim metrics experiments
             experiments/cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# `cmake --install`: the CMake package (find_package(leash), cmake/LeashPackage.cmake).
include(LeashPackage)

# Header-only scenes the tests and the benchmarks share (tests/fixtures).
if(LEASH_BUILD_TESTS OR LEASH_BUILD_BENCH)
  add_subdirectory(tests/fixtures)
endif()
if(LEASH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LEASH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(LEASH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
