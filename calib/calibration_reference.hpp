// What the live integrity checks (calib/mount_monitor.hpp, calib/field_disturbance.hpp) compare
// with: the committed misalignment with its 1-sigma and the field geometry of the swing it came
// from, as the compass saw it. Angles radians; field values in the swing's units (microtesla in
// the gateway); vectors in the SENSOR frame (docs/conventions.md).
#pragma once

#include <Eigen/Core>

#include "calib/calibration_result.hpp"
#include "calib/misalignment.hpp"

namespace cgw::calib {

struct CalibrationReference {
  Misalignment misalignment;  // committed, radians
  double sigma_alpha_rad = 0.0;
  double sigma_beta_rad = 0.0;
  Eigen::Vector3d circle_centre_sensor = Eigen::Vector3d::Zero();  // swing circle centre
  double radius = 0.0;        // in-plane field R of the swing circle; > 0
  double plane_offset = 0.0;  // n . m on the swing plane: vertical field + hard iron along n
  double noise_sigma = 0.0;   // per-axis field noise of the swing

  // F0 = hypot(R, offset) and I0 = atan2(offset, R) (down positive): the local field as the
  // compass sees it, hard iron along n included (it cannot be told from the vertical field).
  double magnitude() const noexcept;
  double inclination_rad() const noexcept;
};

CalibrationReference calibration_reference(const CalibrationResult& r) noexcept;

}  // namespace cgw::calib
