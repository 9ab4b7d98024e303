// The verdict on a calibration: which reasons apply to the measured diagnostics, and the quality
// they imply. Kept apart from the estimators so every rule is testable with plain numbers.
// Rules and thresholds: EstimatorThresholds (calib/estimator_options.hpp), docs/calibration.md.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "calib/estimator_options.hpp"
#include "calib/misalignment.hpp"
#include "calib/quality.hpp"
#include "calib/reason.hpp"

namespace cgw::calib {

struct Diagnostics {
  std::size_t samples = 0;
  std::size_t non_finite_samples = 0;
  double coverage_deg = 0.0;
  double radius = 0.0;            // in-plane radius R
  double field_magnitude = 0.0;   // |field| estimate, sqrt(R^2 + plane_offset^2)
  double out_of_plane_rms = 0.0;  // of the TLS plane (a property of the data, not the method)
  double noise_sigma = 0.0;       // sample-to-sample noise along the normal (noise_estimate.hpp)
  Misalignment misalignment;
  bool converged = true;                  // false: paper method hit max_iterations
  std::optional<double> accel_angle_deg;  // accelerometer vs magnetic body z
};

struct Verdict {
  Quality quality = Quality::good;
  std::vector<Reason> reasons;
};

Verdict judge(const Diagnostics& d, const EstimatorOptions& opts);

}  // namespace cgw::calib
