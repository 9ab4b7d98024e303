# The gateway's pure pipeline stages (no I/O): sample processor, output messages, TX schedule;
# and the [serial] settings as the reader gets them (one pty test, host only).
cgw_add_unit_test(pipeline_test
  SOURCES sample_processor_test.cpp output_messages_test.cpp tx_schedule_test.cpp
          rate_of_turn_test.cpp sample_cadence_test.cpp
          field_preference_test.cpp sensor_mode_keeper_test.cpp reader_settings_test.cpp
          real_lines_test.cpp on_sample_tx_test.cpp
          ${PROJECT_SOURCE_DIR}/tests/serial/test_pty.cpp
  LIBS cgw::gateway util)

# Counts allocations on the per-line path with a replaced global operator new: an executable of
# its own, and not where AddressSanitizer replaces the allocator.
if(NOT CGW_SANITIZERS MATCHES "address")
  cgw_add_unit_test(per_line_allocation_test
    SOURCES per_line_allocation_test.cpp
    LIBS cgw::gateway)
endif()

# The integrity stage on compass-sim drives played in-process (issue 15).
cgw_add_unit_test(pipeline_integrity_monitor_test
  SOURCES integrity_monitor_test.cpp integrity_log_text_test.cpp
  LIBS cgw::gateway cgw::compass_sim_core)
