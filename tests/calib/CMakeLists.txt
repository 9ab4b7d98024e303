cgw_add_unit_test(calib_misalignment_test SOURCES misalignment_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_paper_method_test SOURCES paper_method_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_plane_fit_test SOURCES plane_fit_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_estimate_test SOURCES estimate_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_fits_test SOURCES fits_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_attitude_compensation_test SOURCES attitude_compensation_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_accel_check_test SOURCES accel_check_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_coverage_tracker_test SOURCES coverage_tracker_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_csv_reader_test SOURCES csv_reader_test.cpp
                  LIBS cgw::compass_calibrate_core)
cgw_add_unit_test(calib_csv_reader_equivalence_test SOURCES csv_reader_equivalence_test.cpp
                  LIBS cgw::compass_calibrate_core)
cgw_add_script_test(calib_compass_calibrate_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compass_calibrate_cli_test.py
          $<TARGET_FILE:compass-calibrate> ${PROJECT_SOURCE_DIR}/tests/data/calib
  LABELS calib)
cgw_add_unit_test(calib_method_comparison_test SOURCES method_comparison_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_candump_reader_test SOURCES candump_reader_test.cpp
                  LIBS cgw::compass_calibrate_core)
cgw_add_unit_test(calib_mount_monitor_test SOURCES mount_monitor_test.cpp
                  LIBS cgw::calib cgw::compass_sim_core)
cgw_add_unit_test(calib_field_disturbance_test SOURCES field_disturbance_test.cpp
                  LIBS cgw::calib cgw::compass_sim_core)
# 1,000 simulated 30-min drives in-process: about 20-30 s on the build VM (docs/calibration.md).
cgw_add_unit_test(calib_mount_monitor_monte_carlo_test SOURCES mount_monitor_monte_carlo_test.cpp
                  LIBS cgw::calib cgw::compass_sim_core)
