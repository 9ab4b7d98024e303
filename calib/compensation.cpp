#include "calib/compensation.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "calib/units.hpp"

namespace cgw::calib {

Compensator::Compensator(const CommittedCalibration& cal) noexcept
    : misalignment_(cal.misalignment),
      body_from_sensor_(cal.small_angle
                            ? small_angle_body_from_sensor(cal.misalignment)
                            : Eigen::Matrix3d(sensor_from_body(cal.misalignment).transpose())),
      iron_matrix_(Eigen::Matrix2d::Identity()),
      iron_offset_(Eigen::Vector2d::Zero()),
      iron_on_(cal.iron_correction_enabled && cal.in_plane_iron.has_value()),
      small_angle_(cal.small_angle) {
  if (iron_on_) {
    iron_matrix_ = cal.in_plane_iron->soft_iron_correction;
    iron_offset_ = cal.in_plane_iron->hard_iron_body_xy;
  }
}

CarrierField Compensator::compensate(const Eigen::Vector3d& field_sensor, const SensorTilt& tilt,
                                     bool with_carrier_tilt) const noexcept {
  CarrierField out;
  Eigen::Vector3d b = body_from_sensor_ * field_sensor;
  if (iron_on_) b.head<2>() = iron_matrix_ * (b.head<2>() - iron_offset_);
  out.field_body = b;

  bool have_down = false;
  Eigen::Vector3d down_body;
  if (tilt.accel_sensor) {
    down_body = body_from_sensor_ * -*tilt.accel_sensor;  // specific force points up
    const double n2 = down_body.squaredNorm();
    have_down = n2 > 0.0;
    if (have_down) down_body /= std::sqrt(n2);
  } else if (tilt.pitch_sensor_deg && tilt.roll_sensor_deg) {
    down_body = body_from_sensor_ * down_from_tilt(deg_to_rad(*tilt.pitch_sensor_deg),
                                                   deg_to_rad(*tilt.roll_sensor_deg));
    have_down = true;
    // Eq. 2 is not a rotation: the down vector loses its unit length (second order).
    if (small_angle_) down_body.normalize();
  }
  if (have_down) {
    out.heading_magnetic_deg = heading_from_unit_down_deg(b, down_body);
    out.tilt_compensated = true;
    if (with_carrier_tilt) out.carrier_tilt = tilt_from_down(down_body);
  } else {
    out.heading_magnetic_deg = wrap_360(rad_to_deg(std::atan2(-b.y(), b.x())));
  }
  return out;
}

AttitudeDeg Compensator::carrier_attitude(const AttitudeDeg& sensor) const noexcept {
  return attitude_from_body_from_nav(
      body_from_sensor_ * body_from_nav(deg_to_rad(sensor.heading_deg),
                                        deg_to_rad(sensor.pitch_deg), deg_to_rad(sensor.roll_deg)));
}

CarrierField compensate_field(const CommittedCalibration& cal, const Eigen::Vector3d& field_sensor,
                              const SensorTilt& tilt) noexcept {
  return Compensator(cal).compensate(field_sensor, tilt);
}

}  // namespace cgw::calib
