# The calibration math (calib/) and compass-calibrate's readers. Few executables on purpose: each
# is a unity build (cmake/CgwTesting.cmake), and one link of many files costs less than many links.
cgw_add_unit_test(calib_unit_tests
  SOURCES misalignment_test.cpp paper_method_test.cpp plane_fit_test.cpp estimate_test.cpp
          fits_test.cpp attitude_compensation_test.cpp accel_check_test.cpp
          coverage_tracker_test.cpp method_comparison_test.cpp
  LIBS cgw::calib)
cgw_add_unit_test(calib_readers_test
  SOURCES csv_reader_test.cpp csv_reader_equivalence_test.cpp candump_reader_test.cpp
  LIBS cgw::compass_calibrate_core SHARDS 2)
cgw_add_script_test(calib_compass_calibrate_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compass_calibrate_cli_test.py
          $<TARGET_FILE:compass-calibrate> ${PROJECT_SOURCE_DIR}/tests/data/calib
  LABELS calib)
# The integrity monitors (mount shift, field disturbance) on compass-sim drives played in-process.
cgw_add_unit_test(calib_monitor_test SOURCES mount_monitor_test.cpp field_disturbance_test.cpp
                  LIBS cgw::calib cgw::compass_sim_core)
# 800 simulated 30-min drives in-process (200 per case): about 20-30 s on the build VM
# (docs/calibration.md), minutes under ASan at -O1. An executable of its own, and where CTest runs one test per
# executable (CGW_CTEST_PER_CASE=OFF) one shard per case, so that its four cases run side by side.
cgw_add_unit_test(calib_mount_monitor_monte_carlo_test SOURCES mount_monitor_monte_carlo_test.cpp
                  LIBS cgw::calib cgw::compass_sim_core SHARDS 4)
