# compass-ctl: the operator's CAN tool (docs/compass-ctl.md). The pure parts (gateway view,
# command/ack/retry machine, words, progress and screens, the session report, the reading of
# an adoption) are a library the
# unit tests link; only can_port.cpp touches a file descriptor. The profile adapters
# (*_ctl_profile.cpp) decode with the codecs of can/, can/nmea2000 and can/j1939.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(cgw_compass_ctl_core STATIC
  adoption.cpp
  bus_address.cpp
  command_exchange.cpp
  ctl_words.cpp
  gateway_view.cpp
  j1939_ctl_profile.cpp
  native_ctl_profile.cpp
  nmea2000_ctl_profile.cpp
  progress_text.cpp
  session_report.cpp
  view_text.cpp
)
add_library(cgw::compass_ctl_core ALIAS cgw_compass_ctl_core)
target_include_directories(cgw_compass_ctl_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_compass_ctl_core PUBLIC cgw::can cgw::nmea2000 cgw::j1939 cgw::netmgmt cgw::calib
                                           cgw::calibration_plot
                                           nlohmann_json::nlohmann_json PRIVATE cgw::warnings)

add_executable(compass-ctl main.cpp can_port.cpp gateway_link.cpp ctl_commands.cpp
                           calibrate_command.cpp adopt_command.cpp)
target_link_libraries(compass-ctl PRIVATE cgw::compass_ctl_core CLI11::CLI11 cgw::warnings)
target_compile_definitions(compass-ctl PRIVATE CGW_VERSION="${PROJECT_VERSION}")
install(TARGETS compass-ctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
