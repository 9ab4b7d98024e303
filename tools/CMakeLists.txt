# Tools: simulator, offline calibration CLI, CAN decoder, benchmarks; scripts (vcan-run,
# install-deps, test-all, demo) live beside them and are installed as they are.
install(PROGRAMS vcan-run DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(sub calibration-plot compass-sim compass-calibrate compass-decode compass-ctl bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
