# compass-ctl: its pure parts as unit tests; the tool itself end to end in tests/e2e
# (test_compass_ctl_e2e.py, label vcan).
foreach(t command_exchange gateway_view ctl_words progress_text session_report ctl_profile
    bus_address adoption)
  cgw_add_unit_test(ctl_${t}_test SOURCES ${t}_test.cpp LIBS cgw::compass_ctl_core)
endforeach()
