# cgw_netmgmt: ISO 11783-5 / SAE J1939-81 network management, shared by the NMEA 2000 profile and
# the J1939 profile: the 64-bit NAME, the address-claim state machine and the ISO Request policy.
# Pure C++ on <chrono>: no sockets, no Asio, no clock reads; it returns abstract actions and the
# profiles encode the frames.
add_library(cgw_netmgmt STATIC
  address_claimer.cpp
)
add_library(cgw::netmgmt ALIAS cgw_netmgmt)
target_include_directories(cgw_netmgmt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_netmgmt PRIVATE cgw::warnings)
