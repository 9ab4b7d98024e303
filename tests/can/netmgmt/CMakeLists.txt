# Tests of can/netmgmt: the NAME, the address-claim state machine (time injected) and the ISO
# Request policy (host); the claimant.py helper that the vcan tests of the profiles use to occupy
# and contest addresses, tested against itself on vcan0 (under tools/vcan-run).
cgw_add_unit_test(netmgmt_unit_tests
  SOURCES
    address_claimer_test.cpp
    iso_name_test.cpp
    request_policy_test.cpp
  LIBS cgw::netmgmt)

cgw_add_vcan_script_test(netmgmt_claimant_vcan_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/claimant_vcan_test.py
          ${CMAKE_CURRENT_SOURCE_DIR}/claimant.py
  LABELS can
  TIMEOUT 120)
