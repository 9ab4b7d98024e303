# cgw_calib: the calibration math (misalignment model, estimators, diagnostics, heading). Pure
# C++ on Eigen: no I/O, no clocks, no globals, so every function is testable without hardware.
add_library(cgw_calib STATIC
  accel_check.cpp
  attitude.cpp
  calibration_reference.cpp
  circle_fit.cpp
  compensation.cpp
  coverage.cpp
  coverage_tracker.cpp
  cusum.cpp
  deviation.cpp
  ellipse_fit.cpp
  estimate.cpp
  estimator_options.cpp
  field_disturbance.cpp
  in_plane_iron.cpp
  misalignment.cpp
  mount_monitor.cpp
  noise_estimate.cpp
  paper_method.cpp
  plane_fit.cpp
  quality.cpp
  reason.cpp
  swing_geometry.cpp
  verdict.cpp
)
add_library(cgw::calib ALIAS cgw_calib)
target_include_directories(cgw_calib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cgw_calib PUBLIC Eigen3::Eigen Boost::headers PRIVATE cgw::warnings)
