# The calibration figure (SVG) shared by compass-calibrate --plot and compass-ctl --report: one
# plotting code for both tools.
add_library(cgw_calibration_plot STATIC svg_plot.cpp)
add_library(cgw::calibration_plot ALIAS cgw_calibration_plot)
target_include_directories(cgw_calibration_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_calibration_plot PUBLIC cgw::calib PRIVATE cgw::warnings)
