# The gateway daemon: serial input (gateway/serial: parsers, line framer, reader), the
# sample -> compensation -> CAN pipeline, the calibration session, durable calibration,
# configuration, and main().
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/serial/CMakeLists.txt)
  add_subdirectory(serial)
endif()
add_library(cgw_gateway INTERFACE)
add_library(cgw::gateway ALIAS cgw_gateway)
target_link_libraries(cgw_gateway INTERFACE cgw::calib cgw::can)
