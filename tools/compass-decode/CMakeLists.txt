# compass-decode: decodes candump output (default and -L formats) with the native message catalog
# or (--profile nmea2000, --profile j1939) the NMEA 2000 or J1939 one, prints the profile's DBC
# (--print-dbc) and checks a DBC file against the catalog (--check-dbc).
find_package(CLI11 REQUIRED)

add_library(cgw_frame_text STATIC frame_text.cpp j1939_frame_text.cpp n2k_frame_text.cpp)
target_include_directories(cgw_frame_text PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_frame_text PUBLIC cgw::can cgw::nmea2000 cgw::j1939
                                     PRIVATE cgw::warnings)

add_executable(compass-decode main.cpp)
target_link_libraries(compass-decode PRIVATE cgw_frame_text cgw::can cgw::nmea2000 cgw::j1939
                                             CLI11::CLI11 cgw::warnings)
install(TARGETS compass-decode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
