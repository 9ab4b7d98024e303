# Tools: simulator, offline calibration CLI, CAN decoder, benchmarks; scripts (vcan-run,
# install-deps, test-all, demo) live beside them and are installed as they are.
install(PROGRAMS vcan-run DESTINATION ${CMAKE_INSTALL_BINDIR})
