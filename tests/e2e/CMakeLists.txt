# End-to-end tests: compass-sim (pty) -> compass-gateway -> vcan0 <- a CAN client decoding with
# the shipped DBC (canmatrix). One CTest test per scenario class, each in its own UML instance,
# so `ctest -j2` runs two at a time. They need the binaries: build `all` first.
set(_e2e ${CMAKE_CURRENT_SOURCE_DIR}/test_gateway_e2e.py)
foreach(scenario E2eCalibration E2eHmr3300ModeSwitch E2eHmr3300Reconnect E2eCommandsAndPersistence
    E2eFaults E2eShutdown E2eExtendedIds)
  cgw_add_vcan_script_test(e2e_${scenario}
    COMMAND /usr/bin/python3 -u ${_e2e} -v ${scenario} TIMEOUT 400 LABELS e2e)
endforeach()

# The NMEA 2000 profile end to end: canboatjs decoding, address claim contests, calibration over
# the proprietary PGNs.
set(_e2e_n2k ${CMAKE_CURRENT_SOURCE_DIR}/test_nmea2000_e2e.py)
foreach(scenario E2eN2kCanboatjs E2eN2kAddressClaim E2eN2kCalibration)
  cgw_add_vcan_script_test(e2e_${scenario}
    COMMAND /usr/bin/python3 -u ${_e2e_n2k} -v ${scenario} TIMEOUT 400 LABELS e2e)
endforeach()

# The J1939 profile end to end on the kernel's J1939 stack: address claims against j1939acd, 65256
# and 61459 decoded with the shipped J1939 DBC against the simulator's truth, DM1 through BAM to a
# J1939 socket.
set(_e2e_j1939 ${CMAKE_CURRENT_SOURCE_DIR}/test_j1939_e2e.py)
foreach(scenario E2eJ1939AddressClaim E2eJ1939DataAndDbc E2eJ1939Dm1Bam)
  cgw_add_vcan_script_test(e2e_${scenario}
    COMMAND /usr/bin/python3 -u ${_e2e_j1939} -v ${scenario} TIMEOUT 400 LABELS e2e)
endforeach()

# A hostile or busy bus (issue 11): a flood on the command ID as fast as one process can send,
# with the heading rate, acks, drops, CPU and log lines reported (docs/PERFORMANCE.md).
cgw_add_vcan_script_test(e2e_E2eCommandFlood
  COMMAND /usr/bin/python3 -u ${CMAKE_CURRENT_SOURCE_DIR}/test_flood_e2e.py -v E2eCommandFlood
  TIMEOUT 400 LABELS e2e)
# Alone on the machine: the flood takes the CPU it can get, and so would a second UML instance.
if(TEST e2e_E2eCommandFlood)
  set_tests_properties(e2e_E2eCommandFlood PROPERTIES RUN_SERIAL TRUE)
endif()

# compass-ctl end to end: calibrate/commit/abort/Ctrl-C and the report, status exit codes and
# watch on a pty, a missing ack retried (through a bridge to vcan1 that drops the first ack).
set(_e2e_ctl ${CMAKE_CURRENT_SOURCE_DIR}/test_compass_ctl_e2e.py)
foreach(scenario E2eCtlCalibrate E2eCtlStatus E2eCtlRetry)
  cgw_add_vcan_script_test(e2e_${scenario} IFACES 2
    COMMAND /usr/bin/python3 -u ${_e2e_ctl} -v ${scenario} TIMEOUT 400 LABELS e2e)
endforeach()

# compass-ctl on the NMEA 2000 and J1939 profiles: the gateway found by its NAME, the tool's
# address claimed, status, calibrate --commit and abort (short swings).
set(_e2e_ctl_profiles ${CMAKE_CURRENT_SOURCE_DIR}/test_compass_ctl_profiles_e2e.py)
foreach(scenario E2eCtlNmea2000 E2eCtlJ1939)
  cgw_add_vcan_script_test(e2e_${scenario}
    COMMAND /usr/bin/python3 -u ${_e2e_ctl_profiles} -v ${scenario} TIMEOUT 300 LABELS e2e)
endforeach()

# The integrity monitors end to end (issue 15): circling after a swing, a 2 deg remount,
# ShiftSuspected with the new angles, AdoptMonitorEstimate and the heading against the truth;
# `disturb 5 3`: the flag, SensorState FieldDisturbed and HeadingSigma rising and falling.
set(_e2e_integrity ${CMAKE_CURRENT_SOURCE_DIR}/test_integrity_e2e.py)
foreach(scenario E2eIntegrityRemount E2eIntegrityDisturbance)
  cgw_add_vcan_script_test(e2e_${scenario}
    COMMAND /usr/bin/python3 -u ${_e2e_integrity} -v ${scenario} TIMEOUT 400 LABELS e2e)
endforeach()

# The longest scenario (about 3 minutes of real time, most of it waiting for the circling) starts
# first, so that a parallel run (tools/test-all runs the vcan tests one per CPU) does not end
# with it alone. CTest orders by its cost data, which a fresh clone does not have yet.
if(TEST e2e_E2eIntegrityRemount)
  set_tests_properties(e2e_E2eIntegrityRemount PROPERTIES COST 1000)
endif()
