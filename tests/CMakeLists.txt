# Test tree: one folder per module. Unit tests need nothing but the host; tests labelled `vcan`
# run through tools/vcan-run (see cmake/CgwTesting.cmake).
add_subdirectory(foundation)
add_subdirectory(calib)
