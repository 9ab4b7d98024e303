# cgw_can: SocketCAN on Boost.Asio and the gateway's CAN frame codecs. Depends on Boost.Asio only
# (plus the kernel's CAN headers); the calibration math never sees a socket.
#   message catalog -> generic codec -> typed messages; catalog -> DBC text
#   transport: pure policy (tx queue, bus state, transport core, netlink link report) + thin
#   Asio layer (CAN_RAW socket, NETLINK_ROUTE query)
add_library(cgw_can STATIC
  bus_state_tracker.cpp
  candump_format.cpp
  dbc_writer.cpp
  error_frame.cpp
  id_scheme.cpp
  link_query.cpp
  messages.cpp
  netlink_link_report.cpp
  number_text.cpp
  raw_protocol.cpp
  signal_codec.cpp
  socket_can_transport.cpp
  transport_core.cpp
  tx_queue.cpp
)
add_library(cgw::can ALIAS cgw_can)
target_include_directories(cgw_can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_can PUBLIC Boost::headers Threads::Threads PRIVATE cgw::warnings)
target_compile_definitions(cgw_can PUBLIC BOOST_ASIO_NO_DEPRECATED)

# The wire layers of the network profiles, each in its own folder and library:
#   netmgmt/   ISO 11783-5 / J1939-81 network management, pure (NAME, address claim, requests)
#   nmea2000/  NMEA 2000 identifiers, fast packets, the PGNs the gateway sends and receives
foreach(sub netmgmt nmea2000 j1939)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
