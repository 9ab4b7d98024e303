# Tests of can/j1939's wire layer (the J1939 profile's PGNs): identifiers, the catalog, the
# codecs of 65256/61459 and the native payloads, DM1/DM2, BAM reassembly, the J1939 DBC's drift
# check (host); the third-party check: canmatrix loads the DBC (J1939PG frames) and decodes our
# payloads with it; compass-decode --profile j1939 on golden input.
cgw_add_unit_test(j1939_unit_tests
  SOURCES
    catalog_test.cpp
    codec_test.cpp
    diagnostics_test.cpp
    j1939_dbc_test.cpp
    j1939_id_test.cpp
    native_payloads_test.cpp
    standard_pgns_test.cpp
    tp_bam_assembler_test.cpp
  LIBS cgw::j1939)

# Writes frames of every message of the J1939 DBC (typical, limit, not-available, error values)
# as candump -L lines plus a JSON of what it encoded; the script test below decodes them with
# canmatrix and the shipped DBC.
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(j1939_emitter j1939_emitter.cpp)
target_link_libraries(j1939_emitter PRIVATE cgw::j1939 nlohmann_json::nlohmann_json
                                            cgw::warnings)

set(CGW_SYSTEM_PYTHON /usr/bin/python3)
cgw_add_script_test(j1939_dbc_canmatrix_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/j1939_canmatrix_test.sh $<TARGET_FILE:j1939_emitter>
          ${PROJECT_SOURCE_DIR}
  LABELS can TIMEOUT 120)
cgw_add_script_test(j1939_compass_decode_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compass_decode_j1939_test.sh $<TARGET_FILE:compass-decode>
          ${PROJECT_SOURCE_DIR} $<TARGET_FILE:j1939_emitter>
  LABELS can TIMEOUT 120)
