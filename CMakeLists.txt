cmake_minimum_required(VERSION 3.25)
project(compass-gateway VERSION 0.1.0 LANGUAGES CXX)

# compass-gateway: an electronic-compass -> CAN gateway that removes the compass's installation
# misalignment (see docs/architecture.md for how the folders below fit together).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Every executable (product, tools, tests) lands in build/bin so scripts find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

set(CGW_SANITIZE OFF CACHE STRING
    "Sanitizers: OFF, ON (= address + undefined), or undefined (UBSan only)")
set_property(CACHE CGW_SANITIZE PROPERTY STRINGS OFF ON undefined)
option(CGW_BUILD_TESTS "Build the test suite" ON)
option(CGW_BUILD_BENCHMARKS "Build the Google Benchmark harnesses" ON)
# libFuzzer targets for every parser and decoder (tests/fuzz, tools/fuzz-all; clang++ only). The
# whole tree then gets ASan + UBSan and coverage feedback, so the fuzzers see into the libraries.
option(CGW_FUZZ "Build the libFuzzer targets of tests/fuzz (clang++; implies CGW_SANITIZE=ON)" OFF)
if(CGW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CGW_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(CGW_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CgwCompileOptions)
include(CgwManPage)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

add_subdirectory(calib)
add_subdirectory(can)
add_subdirectory(dbc)
add_subdirectory(gateway)
add_subdirectory(tools)

if(CGW_BUILD_TESTS)
  enable_testing()
  include(CgwTesting)
  add_subdirectory(tests)
endif()

if(CGW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(CgwPackaging)
