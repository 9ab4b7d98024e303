# cgw_calib: the calibration math (misalignment model, estimators, diagnostics, heading). Pure
# C++ on Eigen: no I/O, no clocks, no globals, so every function is testable without hardware.
add_library(cgw_calib STATIC
  estimator_options.cpp
  misalignment.cpp
  quality.cpp
  reason.cpp
)
add_library(cgw::calib ALIAS cgw_calib)
target_include_directories(cgw_calib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_calib PUBLIC Eigen3::Eigen PRIVATE cgw::warnings)
