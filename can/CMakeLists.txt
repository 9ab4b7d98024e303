# cgw_can: SocketCAN on Boost.Asio and the gateway's CAN frame codecs. Depends on Boost.Asio only
# (plus the kernel's CAN headers); the calibration math never sees a socket.
add_library(cgw_can STATIC
  raw_protocol.cpp
)
add_library(cgw::can ALIAS cgw_can)
target_include_directories(cgw_can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_can PUBLIC Boost::headers Threads::Threads PRIVATE cgw::warnings)
target_compile_definitions(cgw_can PUBLIC BOOST_ASIO_NO_DEPRECATED)
