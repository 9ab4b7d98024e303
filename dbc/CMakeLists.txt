# The shipped DBC files: generated from the C++ message catalogs (can/), committed here, and
# checked against the catalogs so they cannot drift:
#   compass_gateway.dbc           the native protocol (can/message_catalog.hpp)
#   compass_gateway_nmea2000.dbc  the NMEA 2000 profile (can/nmea2000/n2k_catalog.hpp), printed
#                                 by compass-decode --profile nmea2000 --print-dbc
#   compass_gateway_j1939.dbc     the J1939 profile (can/j1939/j1939_catalog.hpp), printed by
#                                 compass-decode --profile j1939 --print-dbc
#   - the `dbc-check` target is part of `all`: the build FAILS when a file differs from what
#     compass-decode generates (so no build, and no install, can ship a stale DBC);
#   - the unit tests DbcDrift.ShippedDbcIsWhatTheCatalogGenerates,
#     N2kDbc.ShippedDbcIsWhatTheCatalogGenerates and J1939Dbc.ShippedDbcIsWhatTheCatalogGenerates
#     say the same with a diff;
#   - `cmake --build <build-dir> --target dbc-regenerate` rewrites the files from the catalogs.
# In a cross build compass-decode runs through CMAKE_CROSSCOMPILING_EMULATOR (qemu-user, see
# cmake/toolchain-aarch64-linux-gnu.cmake); natively that variable is empty.
file(GLOB CGW_DBC_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.dbc)
install(FILES ${CGW_DBC_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/compass-gateway)

set(_cgw_dbc ${CMAKE_CURRENT_SOURCE_DIR}/compass_gateway.dbc)
set(_cgw_dbc_stamp ${CMAKE_CURRENT_BINARY_DIR}/compass_gateway.dbc.checked)
set(_cgw_n2k_dbc ${CMAKE_CURRENT_SOURCE_DIR}/compass_gateway_nmea2000.dbc)
set(_cgw_n2k_dbc_stamp ${CMAKE_CURRENT_BINARY_DIR}/compass_gateway_nmea2000.dbc.checked)
set(_cgw_j1939_dbc ${CMAKE_CURRENT_SOURCE_DIR}/compass_gateway_j1939.dbc)
set(_cgw_j1939_dbc_stamp ${CMAKE_CURRENT_BINARY_DIR}/compass_gateway_j1939.dbc.checked)
add_custom_command(
  OUTPUT ${_cgw_dbc_stamp}
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:compass-decode> --check-dbc ${_cgw_dbc}
  COMMAND ${CMAKE_COMMAND} -E touch ${_cgw_dbc_stamp}
  DEPENDS compass-decode ${_cgw_dbc}
  COMMENT "Checking dbc/compass_gateway.dbc against the message catalog"
  VERBATIM)
add_custom_command(
  OUTPUT ${_cgw_n2k_dbc_stamp}
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:compass-decode> --profile nmea2000 --check-dbc ${_cgw_n2k_dbc}
  COMMAND ${CMAKE_COMMAND} -E touch ${_cgw_n2k_dbc_stamp}
  DEPENDS compass-decode ${_cgw_n2k_dbc}
  COMMENT "Checking dbc/compass_gateway_nmea2000.dbc against the NMEA 2000 catalog"
  VERBATIM)
add_custom_command(
  OUTPUT ${_cgw_j1939_dbc_stamp}
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:compass-decode> --profile j1939 --check-dbc ${_cgw_j1939_dbc}
  COMMAND ${CMAKE_COMMAND} -E touch ${_cgw_j1939_dbc_stamp}
  DEPENDS compass-decode ${_cgw_j1939_dbc}
  COMMENT "Checking dbc/compass_gateway_j1939.dbc against the J1939 catalog"
  VERBATIM)
add_custom_target(dbc-check ALL DEPENDS ${_cgw_dbc_stamp} ${_cgw_n2k_dbc_stamp}
                                        ${_cgw_j1939_dbc_stamp})
add_custom_target(dbc-regenerate
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:compass-decode> --write-dbc ${_cgw_dbc}
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:compass-decode> --profile nmea2000 --write-dbc ${_cgw_n2k_dbc}
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:compass-decode> --profile j1939 --write-dbc ${_cgw_j1939_dbc}
  DEPENDS compass-decode
  COMMENT "Regenerating the DBC files from the message catalogs"
  VERBATIM)
