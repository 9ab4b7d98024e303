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
  set(CGW_STAGING_DIR \"${CMAKE_CURRENT_BINARY_DIR}\")
")
install(SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/install_deployment.cmake)
