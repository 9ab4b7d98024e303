# Test registration. Two kinds of tests, one `ctest` runs both:
#   - unit tests: plain GoogleTest executables, run directly, each case its own CTest test;
#   - vcan tests (label `vcan`): need SocketCAN, so CTest runs them through tools/vcan-run, which
#     gives them vcan0..vcanN-1 in a private network namespace, or inside a User-Mode Linux
#     kernel where the host kernel has no CAN (our build and CI machines).

find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

set(CGW_VCAN_RUN ${PROJECT_SOURCE_DIR}/tools/vcan-run CACHE INTERNAL "")

# ASan cannot start inside UML: its shadow memory range overlaps the address space UML gives a
# process. So an ASan tree on a kernel without vcan cannot run vcan tests; the UBSan-only tree
# (CGW_SANITIZE=undefined) runs them instead (.ci/run does both). This is decided here, at
# configure time, loudly, not by skipping at run time.
set(CGW_VCAN_TESTS_ENABLED ON)
if(CGW_SANITIZERS MATCHES "address")
  execute_process(COMMAND ${CGW_VCAN_RUN} --probe OUTPUT_VARIABLE _cgw_vcan_mode
                  OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _cgw_probe_rc)
  if(NOT _cgw_vcan_mode STREQUAL "direct")
    set(CGW_VCAN_TESTS_ENABLED OFF)
    message(WARNING "ASan build on a kernel without vcan: vcan tests are not registered in this "
                    "tree (ASan cannot run under User-Mode Linux). Run them from a "
                    "CGW_SANITIZE=undefined or unsanitized tree.")
  endif()
endif()

set(CGW_GTEST_LIBS GTest::gmock GTest::gtest GTest::gtest_main)

# Test executables are unity builds (CMake UNITY_BUILD, 8 sources per translation unit): every test
# source includes GoogleTest/gmock and most include Eigen, Asio or spdlog, and parsing those again
# for each file was most of a test object's compile time (eight calib test files: 48 CPU-s apart,
# 19 CPU-s as one unit; docs/testing.md). Each test file keeps its helpers in a namespace of its
# own (`namespace <file> { namespace { ... } }`) where a sibling file has a helper of the same
# name, so that the files still compile together and apart. The product's libraries are not
# unity builds: the Release trees and the package compile them as a packager would.
set(CGW_TEST_UNITY_BATCH 8 CACHE STRING "Sources per unity translation unit of a test executable")

# One CTest test per GoogleTest case (the default: a failing case is named, `ctest -R` selects
# cases) or one per executable (OFF): where starting a process is dear (ASan's shadow memory, the
# arm64 tests under qemu-aarch64-static) CI runs each executable once instead of a thousand times.
option(CGW_CTEST_PER_CASE "One CTest test per GoogleTest case (OFF: one per test executable)" ON)

# Test executables are part of `all` unless CGW_TESTS_IN_ALL is OFF (the arm64 cross tree, whose
# `all` is what the package needs; its CI stage builds the unit-tests-<module> targets below).
option(CGW_TESTS_IN_ALL "Build the test executables with the default target" ON)

# Groups of test executables, so that a CI stage builds only what it runs (no edit here when a
# test is added): unit-tests-<module> (the cgw_add_unit_test executables of tests/<module>/),
# unit-tests (all of them) and vcan-tests (everything the vcan tests run: their executables, the
# targets their scripts name with $<TARGET_FILE:...>, and the installed programs, which the
# end-to-end scripts start). tests/CMakeLists.txt creates them with cgw_add_test_group_targets().
function(_cgw_group_test_target name)
  if(NOT CGW_TESTS_IN_ALL)
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  string(REGEX REPLACE "/.*" "" module "${rel}")
  if(module STREQUAL "" OR module STREQUAL "..")  # a unit test registered outside tests/
    set(module other)
  endif()
  set_property(GLOBAL APPEND PROPERTY CGW_UNIT_TEST_MODULES ${module})
  set_property(GLOBAL APPEND PROPERTY CGW_UNIT_TESTS_${module} ${name})
  set(_cgw_module ${module} PARENT_SCOPE)
endfunction()

function(_cgw_note_vcan_targets)
  foreach(arg IN LISTS ARGN)
    string(REGEX MATCHALL "\\$<TARGET_FILE:[^>]+>" refs "${arg}")
    foreach(ref IN LISTS refs)
      string(REGEX REPLACE "^\\$<TARGET_FILE:([^>]+)>$" "\\1" t "${ref}")
      set_property(GLOBAL APPEND PROPERTY CGW_VCAN_TEST_TARGETS ${t})
    endforeach()
  endforeach()
endfunction()

function(cgw_add_test_group_targets)
  get_property(modules GLOBAL PROPERTY CGW_UNIT_TEST_MODULES)
  list(REMOVE_DUPLICATES modules)
  set(all_unit)
  foreach(m IN LISTS modules)
    get_property(t GLOBAL PROPERTY CGW_UNIT_TESTS_${m})
    add_custom_target(unit-tests-${m} DEPENDS ${t})
    list(APPEND all_unit ${t})
  endforeach()
  add_custom_target(unit-tests DEPENDS ${all_unit})
  get_property(vcan GLOBAL PROPERTY CGW_VCAN_TEST_TARGETS)
  get_property(programs GLOBAL PROPERTY CGW_PROGRAMS)
  list(REMOVE_DUPLICATES vcan)
  add_custom_target(vcan-tests DEPENDS ${vcan} ${programs})
endfunction()

# cgw_add_unit_test(<name> SOURCES <src>... [LIBS <lib>...] [SHARDS n])
# Every discovered case gets the label `unit` (gtest_discover_tests splits a list value of
# PROPERTIES into separate properties, so a second label cannot be passed this way; select
# module tests with `ctest -R`).
function(cgw_add_unit_test name)
  cmake_parse_arguments(A "" "SHARDS" "SOURCES;LIBS" ${ARGN})
  if(A_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "cgw_add_unit_test(${name}): unknown arguments: ${A_UNPARSED_ARGUMENTS}")
  endif()
  add_executable(${name} ${A_SOURCES})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON
                                           UNITY_BUILD_BATCH_SIZE ${CGW_TEST_UNITY_BATCH})
  _cgw_group_test_target(${name})
  target_link_libraries(${name} PRIVATE ${A_LIBS} ${CGW_GTEST_LIBS} cgw::warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # The paths come from cgw_test_paths at link time, not as -D: see tests/support/test_paths.hpp.
  target_link_libraries(${name} PRIVATE cgw_test_paths)
  if(CGW_CTEST_PER_CASE)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS unit TIMEOUT 300)
  else()
    # Here a test can carry two labels: `unit` and `unit-<module>` (what tools/cross-test-arm64
    # selects, since only some modules' executables are built there).
    # SHARDS n: a long executable runs as n CTest tests (GoogleTest's own sharding, every case in
    # exactly one shard), so that they run side by side.
    if(A_SHARDS)
      math(EXPR last "${A_SHARDS} - 1")
      foreach(i RANGE ${last})
        add_test(NAME ${name}/shard${i} COMMAND ${name} --gtest_color=no)
        set_tests_properties(${name}/shard${i} PROPERTIES LABELS "unit;unit-${_cgw_module}"
          TIMEOUT 600 ENVIRONMENT "GTEST_TOTAL_SHARDS=${A_SHARDS};GTEST_SHARD_INDEX=${i}")
      endforeach()
    else()
      add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
      set_tests_properties(${name} PROPERTIES LABELS "unit;unit-${_cgw_module}" TIMEOUT 600)
    endif()
  endif()
endfunction()

# cgw_add_vcan_test(<name> SOURCES <src>... [LIBS <lib>...] [IFACES n] [TIMEOUT s])
# One CTest test per executable: each run boots one UML instance (about 3 s).
function(cgw_add_vcan_test name)
  cmake_parse_arguments(A "" "IFACES;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(A_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "cgw_add_vcan_test(${name}): unknown arguments: ${A_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT A_IFACES)
    set(A_IFACES 1)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  add_executable(${name} ${A_SOURCES})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON
                                           UNITY_BUILD_BATCH_SIZE ${CGW_TEST_UNITY_BATCH})
  target_link_libraries(${name} PRIVATE ${A_LIBS} ${CGW_GTEST_LIBS} cgw::warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # The paths come from cgw_test_paths at link time, not as -D: see tests/support/test_paths.hpp.
  target_link_libraries(${name} PRIVATE cgw_test_paths)
  if(NOT CGW_TESTS_IN_ALL)
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
  set_property(GLOBAL APPEND PROPERTY CGW_VCAN_TEST_TARGETS ${name})
  if(CGW_VCAN_TESTS_ENABLED)
    _cgw_register_vcan(${name} ${A_IFACES} ${A_TIMEOUT} "${A_LABELS}"
                       $<TARGET_FILE:${name}> --gtest_color=no)
  endif()
endfunction()

# cgw_add_vcan_script_test(<name> COMMAND <cmd> [args...] [IFACES n] [TIMEOUT s])
# Targets named in COMMAND as $<TARGET_FILE:x> are built by the vcan-tests target.
# For tests written as scripts (candump/cansend clients, end-to-end runs of the binaries).
function(cgw_add_vcan_script_test name)
  cmake_parse_arguments(A "" "IFACES;TIMEOUT" "COMMAND;LABELS" ${ARGN})
  if(A_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "cgw_add_vcan_script_test(${name}): unknown arguments: ${A_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT A_IFACES)
    set(A_IFACES 1)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  _cgw_note_vcan_targets(${A_COMMAND})
  if(CGW_VCAN_TESTS_ENABLED)
    _cgw_register_vcan(${name} ${A_IFACES} ${A_TIMEOUT} "${A_LABELS}" ${A_COMMAND})
  endif()
endfunction()

function(_cgw_register_vcan name ifaces timeout labels)
  add_test(NAME ${name}
           COMMAND ${CGW_VCAN_RUN} --ifaces ${ifaces} --timeout ${timeout} -- ${ARGN}
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  # CTest's own timeout is a backstop only: the runner times out first and cleans up its UML.
  math(EXPR backstop "${timeout} + 60")
  set_tests_properties(${name} PROPERTIES LABELS "vcan;${labels}" TIMEOUT ${backstop}
    ENVIRONMENT "CGW_SOURCE_DIR=${PROJECT_SOURCE_DIR};CGW_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# cgw_add_script_test(<name> COMMAND <cmd> [args...] [LABELS ...] [TIMEOUT s])
# Host-side script tests (no CAN needed, or tests of the runner itself).
function(cgw_add_script_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "COMMAND;LABELS" ${ARGN})
  if(A_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "cgw_add_script_test(${name}): unknown arguments: ${A_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${A_COMMAND} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "script;${A_LABELS}" TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "CGW_SOURCE_DIR=${PROJECT_SOURCE_DIR};CGW_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()
