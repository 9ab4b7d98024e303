# Tests of can/nmea2000 (the NMEA 2000 profile's wire layer): identifiers, fast packets, every
# typed PGN, the proprietary PGNs, golden frames, the NMEA 2000 DBC's drift check (host); the
# third-party checks: canboatjs decodes every PGN we encode (tools/n2k), canmatrix loads the
# DBC and decodes our single frames with it; compass-decode --profile nmea2000 on golden input.
cgw_add_unit_test(nmea2000_unit_tests
  SOURCES
    fast_packet_test.cpp
    golden_frames_test.cpp
    n2k_dbc_test.cpp
    n2k_id_test.cpp
    proprietary_test.cpp
    standard_pgns_test.cpp
  LIBS cgw::nmea2000)

# Writes every PGN (typical, limit, not-available values, fast packets) as candump -L lines plus
# a JSON of what it encoded; the script tests below decode them with canboatjs and canmatrix.
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(n2k_emitter n2k_emitter.cpp)
target_link_libraries(n2k_emitter PRIVATE cgw::nmea2000 nlohmann_json::nlohmann_json
                                          cgw::warnings)

set(CGW_SYSTEM_PYTHON /usr/bin/python3)
cgw_add_script_test(nmea2000_canboatjs_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/n2k_canboatjs_test.sh $<TARGET_FILE:n2k_emitter>
          ${PROJECT_SOURCE_DIR}
  LABELS can TIMEOUT 120)
cgw_add_script_test(nmea2000_dbc_canmatrix_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/n2k_canmatrix_test.sh $<TARGET_FILE:n2k_emitter>
          ${PROJECT_SOURCE_DIR}
  LABELS can TIMEOUT 120)
cgw_add_script_test(nmea2000_compass_decode_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compass_decode_n2k_test.sh $<TARGET_FILE:compass-decode>
          ${PROJECT_SOURCE_DIR}
  LABELS can TIMEOUT 120)
