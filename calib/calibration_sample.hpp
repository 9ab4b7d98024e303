// One sample of a calibration swing as the estimators consume it: the magnetic field in the
// SENSOR frame (docs/conventions.md: x forward, y right, z down; any consistent unit, the fits
// are scale-free) plus what else the compass reported at that instant.
#pragma once

#include <optional>

#include <Eigen/Core>

namespace cgw::calib {

struct CalibrationSample {
  Eigen::Vector3d field_sensor = Eigen::Vector3d::Zero();  // sensor frame, any consistent unit

  // The compass's own tilt of its SENSOR frame (nose up / right side down positive), degrees.
  std::optional<double> pitch_sensor_deg;
  std::optional<double> roll_sensor_deg;
  // Accelerometer specific force in the sensor frame, any unit. At rest and level it reads
  // (0, 0, -g): the specific force points up, z is down. Used instead of pitch/roll when present.
  std::optional<Eigen::Vector3d> accel_sensor;

  // Reference MAGNETIC heading of the carrier at this sample (degrees clockwise from north), from
  // a pelorus, a leading line or a gyro corrected for declination. Enables deviation coefficient A.
  std::optional<double> ref_heading_magnetic_deg;

  std::optional<double> time_s;  // informational (plots); the estimators do not need it
};

}  // namespace cgw::calib
