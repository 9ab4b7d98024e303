# cgw_nmea2000: the NMEA 2000 profile's wire layer, pure (no sockets, no clocks): 29-bit
# identifiers, fast packets (encoder and bounded reassembly), the typed standard PGNs, the
# gateway's proprietary PGNs (the native typed messages repacked), the profile's message catalog
# and its DBC text. Depends on cgw_can (signal codec, native messages, DBC writer).
add_library(cgw_nmea2000 STATIC
  fast_packet.cpp
  fast_packet_assembler.cpp
  n2k_codec.cpp
  n2k_dbc.cpp
  n2k_id.cpp
  pgn_list.cpp
  product_information.cpp
  proprietary.cpp
  standard_pgns.cpp
)
add_library(cgw::nmea2000 ALIAS cgw_nmea2000)
target_include_directories(cgw_nmea2000 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_nmea2000 PUBLIC cgw::can PRIVATE cgw::warnings)
