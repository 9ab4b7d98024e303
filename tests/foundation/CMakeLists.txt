# The foundation's own checks: real SocketCAN through Asio, can-utils inside the runner, and the
# runner's honesty (exit status, timeout, parallel instances, cleanup).
cgw_add_vcan_test(can_raw_smoke_test SOURCES can_raw_smoke_test.cpp LIBS cgw::can TIMEOUT 120)
cgw_add_vcan_script_test(can_utils_smoke_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can_utils_smoke_test.sh IFACES 2 TIMEOUT 120)
cgw_add_script_test(vcan_runner_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_runner_test.sh ${CGW_VCAN_RUN}
  LABELS runner TIMEOUT 240)
