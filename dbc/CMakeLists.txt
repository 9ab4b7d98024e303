# The shipped DBC file(s): generated from the C++ message catalog (can/), committed here, and
# checked against the catalog by a test so the two cannot drift.
file(GLOB CGW_DBC_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.dbc)
install(FILES ${CGW_DBC_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/compass-gateway)
