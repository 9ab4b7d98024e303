# The gateway daemon: serial input (gateway/serial), the sample -> compensation -> CAN pipeline,
# the calibration session, durable calibration, configuration, and main().
add_library(cgw_gateway INTERFACE)
add_library(cgw::gateway ALIAS cgw_gateway)
target_link_libraries(cgw_gateway INTERFACE cgw::calib cgw::can)
