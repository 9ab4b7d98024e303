# Tools: simulator, offline calibration CLI, operator tool, CAN decoder, benchmarks. The scripts
# beside them (vcan-run, install-deps, test-all, package, demo) are developer tools and are not
# installed.
foreach(sub calibration-plot compass-sim compass-calibrate compass-decode compass-ctl bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# A manual page for every installed program, from its --help (cmake/CgwManPage.cmake).
cgw_add_man_page(compass-calibrate SECTION 1
  DESCRIPTION "estimate a compass's mounting misalignment from a logged swing")
cgw_add_man_page(compass-decode SECTION 1
  DESCRIPTION "decode candump output with the compass-gateway message catalogs")
cgw_add_man_page(compass-sim SECTION 1 DESCRIPTION "simulated serial electronic compass on a pty")
if(TARGET compass-ctl)
  cgw_add_man_page(compass-ctl SECTION 1 DESCRIPTION "operate a compass-gateway over CAN")
endif()
