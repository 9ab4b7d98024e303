# cgw_j1939: the kernel's J1939 stack (CAN_J1939 sockets) on Boost.Asio, and the J1939 PGNs the
# gateway sends. Address claiming is can/netmgmt's; the transport protocol is the kernel's.
# The wire layer is pure (no sockets, no clocks): identifiers, the profile's catalog and its
# codecs (65256, 61459, the native messages as payloads), DM1/DM2, BAM reassembly for tools,
# and the J1939 DBC text.
add_library(cgw_j1939 STATIC
  diagnostics.cpp
  j1939_codec.cpp
  j1939_dbc.cpp
  j1939_id.cpp
  j1939_transport.cpp
  native_payloads.cpp
  standard_pgns.cpp
  tp_bam_assembler.cpp
)
add_library(cgw::j1939 ALIAS cgw_j1939)
target_include_directories(cgw_j1939 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_j1939 PUBLIC cgw::can Boost::headers Threads::Threads PRIVATE cgw::warnings)
