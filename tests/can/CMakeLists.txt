# Tests of can/: the catalog, the codecs and the golden frames, the DBC drift check, candump
# parsing, error frames, the rtnetlink link-report decoder and the transport policy (host); the
# real SocketCAN transport and the third-party (canmatrix) check of our frames (vcan, under
# tools/vcan-run).
cgw_add_unit_test(can_unit_tests
  SOURCES
    candump_format_test.cpp
    catalog_test.cpp
    dbc_drift_test.cpp
    error_frame_test.cpp
    golden_frames_test.cpp
    id_scheme_test.cpp
    messages_test.cpp
    netlink_link_report_test.cpp
    signal_codec_test.cpp
    transport_core_test.cpp
    tx_queue_test.cpp
  LIBS cgw::can)

# Real sockets on vcan0: filters, timestamps, recvmmsg bursts and receive-queue overflow, error
# frames from anyone, the rtnetlink query, ENOBUFS (sch_plug qdisc), interface down/up and
# delete/recreate while a sender runs.
cgw_add_vcan_test(can_transport_vcan_test
  SOURCES socket_can_transport_vcan_test.cpp
  LIBS cgw::can
  LABELS can
  TIMEOUT 240)

# A real CAN controller driver's state (slcan on a pty, a can-dev driver) as the bus state, and
# error frames injected beside it. Always under UML, even where the host kernel has vcan: slcan
# registers its interface in the initial network namespace, which a direct-mode run (unshare -n)
# cannot see. So not in an ASan tree either (ASan cannot run under UML, cmake/CgwTesting.cmake).
if(NOT CGW_SANITIZERS MATCHES "address")
  cgw_add_vcan_test(can_interface_state_vcan_test
    SOURCES interface_state_vcan_test.cpp
    LIBS cgw::can util
    LABELS can
    TIMEOUT 180)
  if(TEST can_interface_state_vcan_test)
    set_property(TEST can_interface_state_vcan_test APPEND PROPERTY ENVIRONMENT CGW_VCAN_MODE=uml)
  endif()
endif()

# Emits every native message (min, max, typical, not available) on vcan0 and writes what it gave
# the encoder as JSON; the script test below compares canmatrix's decoding with it.
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(can_codec_emitter codec_emitter.cpp)
target_link_libraries(can_codec_emitter PRIVATE cgw::can nlohmann_json::nlohmann_json cgw::warnings)

set(CGW_SYSTEM_PYTHON /usr/bin/python3)
cgw_add_script_test(can_dbc_loads_in_canmatrix
  COMMAND ${CGW_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/canmatrix_load_check.py
          ${PROJECT_SOURCE_DIR}/dbc/compass_gateway.dbc
  LABELS can TIMEOUT 120)
cgw_add_vcan_script_test(can_canmatrix_vcan_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/canmatrix_vcan_test.sh
          $<TARGET_FILE:can_codec_emitter> $<TARGET_FILE:compass-decode>
          ${PROJECT_SOURCE_DIR}/dbc/compass_gateway.dbc
  LABELS can
  TIMEOUT 240)

# compass-decode against golden candump input (every format, unknown IDs, error frames).
cgw_add_script_test(compass_decode_cli_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compass_decode_cli_test.sh $<TARGET_FILE:compass-decode>
          ${PROJECT_SOURCE_DIR}
  LABELS can TIMEOUT 120)

# Tests of the profile wire layers (can/netmgmt, can/nmea2000, can/j1939), one folder each.
foreach(sub netmgmt nmea2000 j1939)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
