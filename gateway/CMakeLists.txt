# The gateway daemon: serial input (gateway/serial: parsers, line framer, reader), the pure core
# (gateway/core: calibration session, durable calibration, configuration, logging), and at this
# level the pipeline (pure: sample processor, output messages, TX schedule) and the Asio wiring
# (GatewayApp, main).
add_subdirectory(serial)
add_subdirectory(core)

add_library(cgw_gateway STATIC
  field_preference.cpp
  output_messages.cpp
  reader_settings.cpp
  sample_processor.cpp
  sensor_mode_keeper.cpp
  tx_schedule.cpp
  gateway_app.cpp
)
add_library(cgw::gateway ALIAS cgw_gateway)
target_include_directories(cgw_gateway PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_gateway
  PUBLIC cgw::calib cgw::can cgw::serial cgw::gateway_core
  PRIVATE cgw::warnings)

add_executable(compass-gateway main.cpp)
target_link_libraries(compass-gateway PRIVATE cgw::gateway cgw::warnings)
install(TARGETS compass-gateway RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
