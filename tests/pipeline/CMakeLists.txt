# The gateway's pure pipeline stages (no I/O): sample processor, output messages, TX schedule.
cgw_add_unit_test(pipeline_test
  SOURCES sample_processor_test.cpp output_messages_test.cpp tx_schedule_test.cpp
  LIBS cgw::gateway)
