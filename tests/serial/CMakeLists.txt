# Serial input (gateway/serial) and the compass simulator (tools/compass-sim). All host tests:
# pseudo-terminals work without CAN. docs/serial-input.md gives the ctest -R line for all of them.
# (cgw_add_unit_test labels every case `unit`; select these with ctest -R.)
cgw_add_unit_test(serial_parsers_test
  SOURCES parsers_test.cpp golden_file.cpp heading_source_test.cpp
  LIBS cgw::serial)
cgw_add_unit_test(serial_framing_test
  SOURCES framing_test.cpp
  LIBS cgw::serial)
cgw_add_unit_test(serial_reader_pty_test
  SOURCES serial_reader_pty_test.cpp test_pty.cpp
  LIBS cgw::serial util)
cgw_add_unit_test(compass_sim_test
  SOURCES compass_sim_test.cpp
  LIBS cgw::compass_sim_core)
cgw_add_unit_test(compass_sim_drive_test
  SOURCES compass_sim_drive_test.cpp
  LIBS cgw::compass_sim_core)
cgw_add_unit_test(compass_sim_e2e_test
  SOURCES compass_sim_e2e_test.cpp sim_process.cpp test_pty.cpp
  LIBS cgw::serial cgw::calib)
add_dependencies(compass_sim_e2e_test compass-sim)
