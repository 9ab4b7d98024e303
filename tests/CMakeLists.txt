# Test tree: one folder per module. Unit tests need nothing but the host; tests labelled `vcan`
# run through tools/vcan-run (see cmake/CgwTesting.cmake). A module folder is picked up as soon
# as it has a CMakeLists.txt, so modules grow independently.

# The checkout's and the build tree's paths, compiled into this one library only (see
# tests/support/test_paths.hpp): the other test objects stay the same from any clone.
add_library(cgw_test_paths STATIC support/test_paths.cpp)
target_include_directories(cgw_test_paths PUBLIC ${PROJECT_SOURCE_DIR})
# A cross build's tests start the tree's programs through the emulator that CTest starts them
# with (qemu-aarch64-static: the host kernel cannot exec an arm64 binary without binfmt_misc,
# and a qemu-user guest's execve of the host's qemu runs natively).
set(_cgw_emulator "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 _cgw_emulator)
endif()
target_compile_definitions(cgw_test_paths PRIVATE
  CGW_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CGW_BINARY_DIR="${PROJECT_BINARY_DIR}"
  CGW_TEST_EMULATOR="${_cgw_emulator}")
target_link_libraries(cgw_test_paths PRIVATE cgw::warnings)

add_subdirectory(foundation)
foreach(sub calib serial can gateway pipeline profiles ctl e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# unit-tests-<module>, unit-tests, vcan-tests (cmake/CgwTesting.cmake): what a CI stage builds.
cgw_add_test_group_targets()
