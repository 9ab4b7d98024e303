# The gateway daemon, one folder per concern (docs/architecture.md):
#   serial/       serial input: parsers, line framer, link machine, Asio reader   (cgw_serial)
#   calibration/  the calibration session state machine and what it decides with (pure)
#   persistence/  durable files: atomic write, the calibration file and its format
#   config/       TOML file + command line -> GatewayConfig, and settings derived from it
#   logging/      the spdlog set-up
#   pipeline/     pure per-sample stages: compensation, output values, TX schedule
#   profiles/     the network profiles: message table + network management per network
#   (this folder) GatewayApp, the Asio wiring of all of the above, and main()
add_subdirectory(serial)

find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(spdlog 1.10 REQUIRED)

# The pure core and its small blocking-I/O helpers (no Asio, no sockets).
add_library(cgw_gateway_core STATIC
  calibration/calibration_record.cpp
  calibration/calibration_session.cpp
  calibration/wire_mapping.cpp
  config/config_loader.cpp
  config/settings_from_config.cpp
  config/strict_parse.cpp
  logging/counter_summary.cpp
  logging/logging.cpp
  persistence/address_store.cpp
  persistence/atomic_file.cpp
  persistence/calibration_file_format.cpp
  persistence/calibration_store.cpp
  persistence/utc_time_text.cpp
)
add_library(cgw::gateway_core ALIAS cgw_gateway_core)
target_include_directories(cgw_gateway_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_gateway_core
  PUBLIC cgw::calib cgw::can Eigen3::Eigen CLI11::CLI11 spdlog::spdlog
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus Boost::headers cgw::warnings)
target_compile_definitions(cgw_gateway_core PRIVATE CGW_VERSION="${PROJECT_VERSION}")

# The pipeline and the profiles (pure), and the Asio wiring.
add_library(cgw_gateway STATIC
  pipeline/field_preference.cpp
  pipeline/integrity_log_text.cpp
  pipeline/integrity_messages.cpp
  pipeline/integrity_monitor.cpp
  pipeline/output_messages.cpp
  pipeline/rate_of_turn.cpp
  pipeline/reader_settings.cpp
  pipeline/sample_cadence.cpp
  pipeline/sample_processor.cpp
  pipeline/sample_tilt.cpp
  pipeline/sensor_mode_keeper.cpp
  profiles/command_budget.cpp
  profiles/j1939_profile.cpp
  profiles/make_profile.cpp
  profiles/native_profile.cpp
  profiles/nmea2000_profile.cpp
  gateway_app.cpp
)
add_library(cgw::gateway ALIAS cgw_gateway)
target_include_directories(cgw_gateway PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_gateway
  PUBLIC cgw::calib cgw::can cgw::j1939 cgw::netmgmt cgw::nmea2000 cgw::serial cgw::gateway_core
  PRIVATE cgw::warnings)
target_compile_definitions(cgw_gateway PRIVATE CGW_VERSION="${PROJECT_VERSION}")

add_executable(compass-gateway main.cpp)
target_link_libraries(compass-gateway PRIVATE cgw::gateway cgw::warnings)
install(TARGETS compass-gateway RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Section 8: a daemon that systemd runs for the whole system (Debian policy 12.1 puts system
# administration programs and daemons there), though it lives in /usr/bin so that it can also be
# run by hand against a simulator.
cgw_add_man_page(compass-gateway SECTION 8
  DESCRIPTION "electronic compass to CAN bus gateway with misalignment calibration")

# Deployment: the hardened systemd unit and the example configuration, installed by
# install_deployment.cmake at install time, so that `cmake --install --prefix P` and DESTDIR
# work: the unit's ExecStart and --config paths are rewritten for the install prefix (with
# /usr they stay as in the source), and the live configuration is created from the example only
# when there is none (never over an administrator's edits).
install(CODE "
  set(CGW_UNIT_SOURCE \"${PROJECT_SOURCE_DIR}/gateway/systemd/compass-gateway.service\")
  set(CGW_EXAMPLE_CONFIG \"${PROJECT_SOURCE_DIR}/gateway/compass-gateway.example.toml\")
  set(CGW_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(CGW_SYSCONFDIR \"${CMAKE_INSTALL_SYSCONFDIR}\")
  set(CGW_DATADIR \"${CMAKE_INSTALL_DATADIR}\")
  set(CGW_LOCALSTATEDIR \"${CMAKE_INSTALL_LOCALSTATEDIR}\")
  set(CGW_STAGING_DIR \"${CMAKE_CURRENT_BINARY_DIR}\")
")
install(SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/install_deployment.cmake)
