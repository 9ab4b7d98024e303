# The gateway daemon: serial input (gateway/serial: parsers, line framer, reader), the pure core
# (gateway/core: calibration session, durable calibration, configuration, logging), and the Asio
# wiring at this level (pipeline, main()).
foreach(sub serial core)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
add_library(cgw_gateway INTERFACE)
add_library(cgw::gateway ALIAS cgw_gateway)
target_link_libraries(cgw_gateway INTERFACE cgw::calib cgw::can)
