# The shipped DBC file(s): generated from the C++ message catalog (can/), committed here, and
# checked against the catalog so the two cannot drift:
#   - the `dbc-check` target is part of `all`: the build FAILS when compass_gateway.dbc differs
#     from `compass-decode --print-dbc` (so no build, and no install, can ship a stale DBC);
#   - the unit test DbcDrift.ShippedDbcIsWhatTheCatalogGenerates says the same with a diff;
#   - `cmake --build <dir> --target dbc-regenerate` rewrites the file from the catalog.
file(GLOB CGW_DBC_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.dbc)
install(FILES ${CGW_DBC_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/compass-gateway)

set(_cgw_dbc ${CMAKE_CURRENT_SOURCE_DIR}/compass_gateway.dbc)
set(_cgw_dbc_stamp ${CMAKE_CURRENT_BINARY_DIR}/compass_gateway.dbc.checked)
add_custom_command(
  OUTPUT ${_cgw_dbc_stamp}
  COMMAND $<TARGET_FILE:compass-decode> --check-dbc ${_cgw_dbc}
  COMMAND ${CMAKE_COMMAND} -E touch ${_cgw_dbc_stamp}
  DEPENDS compass-decode ${_cgw_dbc}
  COMMENT "Checking dbc/compass_gateway.dbc against the message catalog"
  VERBATIM)
add_custom_target(dbc-check ALL DEPENDS ${_cgw_dbc_stamp})
add_custom_target(dbc-regenerate
  COMMAND $<TARGET_FILE:compass-decode> --write-dbc ${_cgw_dbc}
  DEPENDS compass-decode
  COMMENT "Regenerating dbc/compass_gateway.dbc from the message catalog"
  VERBATIM)
