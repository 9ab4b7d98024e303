# Test tree: one folder per module. Unit tests need nothing but the host; tests labelled `vcan`
# run through tools/vcan-run (see cmake/CgwTesting.cmake). A module folder is picked up as soon
# as it has a CMakeLists.txt, so modules grow independently.
add_subdirectory(foundation)
foreach(sub calib serial can gateway pipeline profiles ctl e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# unit-tests-<module>, unit-tests, vcan-tests (cmake/CgwTesting.cmake): what a CI stage builds.
cgw_add_test_group_targets()
