# Unit tests of the gateway's pure core (gateway/config, calibration, persistence, logging): configuration, durable calibration
# store, calibration session, logging set-up; golden files in tests/data/gateway/.
find_package(nlohmann_json 3.10 REQUIRED)

cgw_add_unit_test(gateway_config_test
  SOURCES config_loader_test.cpp strict_parse_test.cpp settings_from_config_test.cpp
  LIBS cgw::gateway_core cgw::serial)
cgw_add_unit_test(gateway_calibration_store_test
  SOURCES calibration_file_format_test.cpp calibration_store_test.cpp atomic_file_test.cpp
          utc_time_text_test.cpp
  LIBS cgw::gateway_core nlohmann_json::nlohmann_json)
cgw_add_unit_test(gateway_calibration_session_test
  SOURCES calibration_session_test.cpp wire_mapping_test.cpp calibration_record_test.cpp
  LIBS cgw::gateway_core)
cgw_add_unit_test(gateway_logging_test SOURCES logging_test.cpp counter_summary_test.cpp
  LIBS cgw::gateway_core)

# The shipped systemd unit must pass systemd's own checker. Decided at configure time, loudly,
# like the vcan tests: a machine without systemd-analyze does not register the test.
find_program(CGW_SYSTEMD_ANALYZE systemd-analyze)
if(CGW_SYSTEMD_ANALYZE)
  cgw_add_script_test(gateway_systemd_unit_test
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_unit_test.sh ${CGW_SYSTEMD_ANALYZE}
            ${PROJECT_SOURCE_DIR}/gateway/systemd/compass-gateway.service
    TIMEOUT 60)
else()
  message(WARNING "systemd-analyze not found: gateway_systemd_unit_test is not registered")
endif()

# The install rules of the systemd unit and the configuration (prefixes, DESTDIR, no overwrite).
cgw_add_script_test(gateway_install_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
          ${PROJECT_BINARY_DIR}/gateway/cmake_install.cmake
          ${PROJECT_SOURCE_DIR}/gateway/systemd/compass-gateway.service
  TIMEOUT 60)
