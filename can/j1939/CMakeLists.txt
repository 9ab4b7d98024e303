# cgw_j1939: the kernel's J1939 stack (CAN_J1939 sockets) on Boost.Asio, and the J1939 PGNs the
# gateway sends. Address claiming is can/netmgmt's; the transport protocol is the kernel's.
add_library(cgw_j1939 STATIC
  j1939_transport.cpp
)
add_library(cgw::j1939 ALIAS cgw_j1939)
target_include_directories(cgw_j1939 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_j1939 PUBLIC cgw::can Boost::headers Threads::Threads PRIVATE cgw::warnings)
