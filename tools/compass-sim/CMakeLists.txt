# compass-sim: a simulated serial compass on a pty (docs/serial-input.md). The physics, the
# device emulation and the formatting live in a library so tests/serial can check them directly.
find_package(CLI11 REQUIRED)

add_library(cgw_compass_sim_core STATIC
  device_emulator.cpp
  fault_injector.cpp
  motion_script.cpp
  pty_device.cpp
  sensor_model.cpp
  sentence_format.cpp
  sim_runner.cpp
  truth_writer.cpp
)
add_library(cgw::compass_sim_core ALIAS cgw_compass_sim_core)
target_include_directories(cgw_compass_sim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_compass_sim_core PUBLIC cgw::calib cgw::serial Eigen3::Eigen
                                           PRIVATE cgw::warnings util)

add_executable(compass-sim main.cpp sim_cli.cpp)
target_link_libraries(compass-sim PRIVATE cgw::compass_sim_core CLI11::CLI11 cgw::warnings)
install(TARGETS compass-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
