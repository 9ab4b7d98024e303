# compass-ctl: its pure parts as unit tests (one executable, a unity build); the tool itself end to
# end in tests/e2e (test_compass_ctl_e2e.py, label vcan).
cgw_add_unit_test(ctl_unit_tests
  SOURCES command_exchange_test.cpp gateway_view_test.cpp ctl_words_test.cpp progress_text_test.cpp
          session_report_test.cpp ctl_profile_test.cpp bus_address_test.cpp adoption_test.cpp
  LIBS cgw::compass_ctl_core)
