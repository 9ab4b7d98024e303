// The live compensation: a committed calibration applied to one compass reading. Sensor-frame
// field (any unit; the gateway uses microtesla) in, carrier-frame field and tilt-compensated
// carrier heading out. Order: misalignment (m_b = M^T m_s), then, when enabled, the in-plane
// iron correction on body x, y, then tilt compensation with the carrier's pitch/roll derived from
// the sensor's pitch/roll or accelerometer. Heading is MAGNETIC; use true_heading_deg() for true.
// The Compensator precomputes everything that depends only on the calibration, so a call costs
// a few multiply-adds and the trigonometry of the tilt and the heading.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "calib/attitude.hpp"
#include "calib/in_plane_iron.hpp"
#include "calib/misalignment.hpp"

namespace cgw::calib {

struct CommittedCalibration {
  Misalignment misalignment;                 // radians
  std::optional<InPlaneIron> in_plane_iron;  // from the swing, if it was fitted
  bool iron_correction_enabled = false;      // apply in_plane_iron (only if present)
  // Remove the misalignment with the paper's small-angle Eq. 2 instead of the exact M^T. Only
  // valid for about +-20 arc-minutes (docs/conventions.md); offered for comparison.
  bool small_angle = false;
};

// What the compass said about its own tilt at the instant of the field reading.
struct SensorTilt {
  std::optional<double> pitch_sensor_deg;
  std::optional<double> roll_sensor_deg;
  std::optional<Eigen::Vector3d> accel_sensor;  // specific force; level at rest reads (0,0,-g)
};

struct CarrierField {
  Eigen::Vector3d field_body = Eigen::Vector3d::Zero();  // carrier frame, input units
  double heading_magnetic_deg = 0.0;    // [0, 360), carrier x axis, clockwise from magnetic north
  bool tilt_compensated = false;        // false: no tilt given, the carrier was assumed level
  std::optional<TiltDeg> carrier_tilt;  // carrier pitch/roll when a tilt was given
};

class Compensator {
 public:
  explicit Compensator(const CommittedCalibration& cal) noexcept;

  // Accelerometer wins over pitch/roll when both are present; pitch/roll need both values.
  // with_carrier_tilt = false leaves carrier_tilt empty and saves its two atan2 (about 20 ns)
  // when only the field and heading are wanted.
  CarrierField compensate(const Eigen::Vector3d& field_sensor, const SensorTilt& tilt = {},
                          bool with_carrier_tilt = true) const noexcept;

  // The attitude-input path: compass heading/pitch/roll to carrier heading/pitch/roll.
  AttitudeDeg carrier_attitude(const AttitudeDeg& sensor) const noexcept;

  const Eigen::Matrix3d& body_from_sensor() const noexcept { return body_from_sensor_; }

 private:
  Misalignment misalignment_;
  Eigen::Matrix3d body_from_sensor_;  // M^T
  Eigen::Matrix2d iron_matrix_;       // identity when the iron correction is off
  Eigen::Vector2d iron_offset_;       // zero when off
  bool iron_on_ = false;
  bool small_angle_ = false;
};

// Convenience for one-off use (builds a Compensator each call).
CarrierField compensate_field(const CommittedCalibration& cal, const Eigen::Vector3d& field_sensor,
                              const SensorTilt& tilt = {}) noexcept;

}  // namespace cgw::calib
