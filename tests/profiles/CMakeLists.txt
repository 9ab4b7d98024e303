# The network profiles (gateway/profiles), pure: driven with frames, outputs and `now`.
cgw_add_unit_test(profiles_test
  SOURCES nmea2000_profile_test.cpp native_profile_test.cpp dtc_tracker_test.cpp
          j1939_profile_test.cpp command_budget_test.cpp
  LIBS cgw::gateway)
