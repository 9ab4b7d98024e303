# cgw_gateway_core: the gateway's pure core and its small, blocking-I/O helpers: the calibration
# session state machine, the durable calibration store, the configuration loader (TOML file +
# command line) and the logging set-up. No Asio, no sockets: the daemon's wiring
# (gateway/*.cpp) turns timers, frames and samples into events and performs the actions.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(spdlog 1.10 REQUIRED)

add_library(cgw_gateway_core STATIC
  atomic_file.cpp
  calibration_file_format.cpp
  calibration_record.cpp
  calibration_session.cpp
  calibration_store.cpp
  config_loader.cpp
  logging.cpp
  settings_from_config.cpp
  strict_parse.cpp
  utc_time_text.cpp
  wire_mapping.cpp
)
add_library(cgw::gateway_core ALIAS cgw_gateway_core)
target_include_directories(cgw_gateway_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_gateway_core
  PUBLIC cgw::calib cgw::can Eigen3::Eigen CLI11::CLI11 spdlog::spdlog
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus Boost::headers cgw::warnings)
target_compile_definitions(cgw_gateway_core PRIVATE CGW_VERSION="${PROJECT_VERSION}")

# Deployment: the hardened systemd unit and the example configuration. The unit names the
# installed binary and configuration paths, so it is rewritten for the install prefix (with
# CMAKE_INSTALL_PREFIX=/usr it is installed unchanged).
set(_cgw_unit_src ${PROJECT_SOURCE_DIR}/gateway/systemd/compass-gateway.service)
set(_cgw_unit_out ${CMAKE_CURRENT_BINARY_DIR}/compass-gateway.service)
file(READ ${_cgw_unit_src} _cgw_unit)
string(REPLACE "/usr/bin/compass-gateway" "${CMAKE_INSTALL_FULL_BINDIR}/compass-gateway"
       _cgw_unit "${_cgw_unit}")
string(REPLACE "/etc/compass-gateway/" "${CMAKE_INSTALL_FULL_SYSCONFDIR}/compass-gateway/"
       _cgw_unit "${_cgw_unit}")
file(GENERATE OUTPUT ${_cgw_unit_out} CONTENT "${_cgw_unit}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_cgw_unit_src})
install(FILES ${_cgw_unit_out} DESTINATION lib/systemd/system)

set(_cgw_example ${PROJECT_SOURCE_DIR}/gateway/compass-gateway.example.toml)
install(FILES ${_cgw_example} DESTINATION ${CMAKE_INSTALL_DATADIR}/compass-gateway)
# The live configuration: installed from the example, never over an administrator's edits.
install(CODE "
  set(_dest \"\$ENV{DESTDIR}${CMAKE_INSTALL_FULL_SYSCONFDIR}/compass-gateway\")
  if(EXISTS \"\${_dest}/compass-gateway.toml\")
    message(STATUS \"Keeping: \${_dest}/compass-gateway.toml\")
  else()
    file(INSTALL \"${_cgw_example}\" DESTINATION \"\${_dest}\" RENAME compass-gateway.toml)
  endif()
")
