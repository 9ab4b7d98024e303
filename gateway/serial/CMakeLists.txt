# cgw_serial: the compass's serial input. Pure parts (protocol parsers, NMEA checksum, line
# framer, link state machine) and the thin Boost.Asio reader that performs the machine's actions.
# Independent of calib/: it speaks CompassSample (sensor frame; degrees, microtesla, g).
add_library(cgw_serial STATIC
  device_path_watch.cpp
  heading_source.cpp
  hmr3300_parser.cpp
  line_framer.cpp
  link_machine.cpp
  nmea_checksum.cpp
  nmea_parser.cpp
  os5000_parser.cpp
  parse_result.cpp
  protocol.cpp
  serial_reader.cpp
  text_fields.cpp
)
add_library(cgw::serial ALIAS cgw_serial)
target_include_directories(cgw_serial PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_serial PUBLIC Boost::headers Eigen3::Eigen Threads::Threads
                                 PRIVATE cgw::warnings)
