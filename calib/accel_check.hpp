// Accelerometer cross-check of a magnetic misalignment estimate. During a level swing (or a full
// uniform swing on any flat surface) the mean gravity direction seen by the sensor is the body z
// axis, an estimate of (alpha, beta) independent of the magnetometer. A difference beyond noise
// points at soft-iron cross-coupling, an accelerometer bias, or a non-level swing.
#pragma once

#include <cstddef>
#include <optional>
#include <span>

#include "calib/calibration_sample.hpp"
#include "calib/misalignment.hpp"

namespace cgw::calib {

struct AccelCheck {
  Misalignment misalignment;     // implied by the mean gravity direction, radians
  double delta_alpha_rad = 0.0;  // accelerometer minus magnetic
  double delta_beta_rad = 0.0;
  double angle_between_rad = 0.0;  // between the two body-z estimates
  std::size_t samples = 0;         // samples that carried pitch/roll or an accelerometer vector
};

// Uses every sample with an accelerometer vector (preferred) or both pitch and roll; nullopt
// when there is none. `magnetic` is the estimate to compare against.
std::optional<AccelCheck> accel_cross_check(std::span<const CalibrationSample> samples,
                                            const Misalignment& magnetic) noexcept;

// The down direction a sample's tilt data imply, in the sensor frame (unit), if any.
std::optional<Eigen::Vector3d> sample_down_sensor(const CalibrationSample& s) noexcept;

}  // namespace cgw::calib
