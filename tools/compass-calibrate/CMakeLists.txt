# compass-calibrate: the offline calibration CLI (docs/calibration.md). CSV and candump-log
# reading and the JSON output live in a small library so tests/calib can check them without
# running the binary; the SVG figure is tools/calibration-plot's.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(cgw_compass_calibrate_core STATIC
  candump_reader.cpp
  csv_reader.cpp
  result_json.cpp
)
add_library(cgw::compass_calibrate_core ALIAS cgw_compass_calibrate_core)
target_include_directories(cgw_compass_calibrate_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_compass_calibrate_core PUBLIC cgw::calib cgw::can cgw::calibration_plot
                                                 cgw::compass_ctl_core
                                                 nlohmann_json::nlohmann_json
                                                 PRIVATE cgw::warnings)

add_executable(compass-calibrate main.cpp)
target_link_libraries(compass-calibrate PRIVATE cgw::compass_calibrate_core CLI11::CLI11
                                                cgw::warnings)
install(TARGETS compass-calibrate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
