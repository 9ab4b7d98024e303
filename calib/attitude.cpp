#include "calib/attitude.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "calib/units.hpp"

namespace cgw::calib {

AttitudeDeg attitude_from_body_from_nav(const Eigen::Matrix3d& c) noexcept {
  AttitudeDeg a;
  a.pitch_deg = rad_to_deg(std::atan2(-c(0, 2), std::sqrt(c(1, 2) * c(1, 2) + c(2, 2) * c(2, 2))));
  a.roll_deg = rad_to_deg(std::atan2(c(1, 2), c(2, 2)));
  a.heading_deg = wrap_360(rad_to_deg(std::atan2(c(0, 1), c(0, 0))));
  return a;
}

Eigen::Matrix3d body_from_nav(double heading_rad, double pitch_rad, double roll_rad) noexcept {
  // R1(roll) R2(pitch) R3(heading) multiplied out: the attitude-input path runs this per sample,
  // and the closed form costs a fraction of two generic 3x3 products (docs/PERFORMANCE.md).
  const double ch = std::cos(heading_rad), sh = std::sin(heading_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  const double sp_ch = sp * ch, sp_sh = sp * sh;
  Eigen::Matrix3d c;
  c << cp * ch, cp * sh, -sp,                               //
      sr * sp_ch - cr * sh, sr * sp_sh + cr * ch, sr * cp,  //
      cr * sp_ch + sr * sh, cr * sp_sh - sr * ch, cr * cp;
  return c;
}

Eigen::Vector3d down_from_tilt(double pitch_rad, double roll_rad) noexcept {
  const double cp = std::cos(pitch_rad);
  return {-std::sin(pitch_rad), cp * std::sin(roll_rad), cp * std::cos(roll_rad)};
}

TiltDeg tilt_from_down(const Eigen::Vector3d& d) noexcept {
  // sqrt rather than hypot: d is a direction of order 1, no overflow to guard against.
  return {rad_to_deg(std::atan2(-d.x(), std::sqrt(d.y() * d.y() + d.z() * d.z()))),
          rad_to_deg(std::atan2(d.y(), d.z()))};
}

AttitudeDeg carrier_attitude_from_sensor(const Misalignment& m,
                                         const AttitudeDeg& sensor) noexcept {
  // C_body<-nav = C_body<-sensor * C_sensor<-nav = M^T * C_sensor<-nav.
  const Eigen::Matrix3d sensor_from_nav = body_from_nav(
      deg_to_rad(sensor.heading_deg), deg_to_rad(sensor.pitch_deg), deg_to_rad(sensor.roll_deg));
  return attitude_from_body_from_nav(sensor_from_body(m).transpose() * sensor_from_nav);
}

TiltDeg carrier_tilt_from_sensor(const Misalignment& m, const TiltDeg& sensor) noexcept {
  const Eigen::Vector3d down_sensor =
      down_from_tilt(deg_to_rad(sensor.pitch_deg), deg_to_rad(sensor.roll_deg));
  return tilt_from_down(sensor_from_body(m).transpose() * down_sensor);
}

double tilt_compensated_heading_deg(const Eigen::Vector3d& m,
                                    const Eigen::Vector3d& down) noexcept {
  return heading_from_unit_down_deg(m, down.normalized());
}

double heading_from_unit_down_deg(const Eigen::Vector3d& m, const Eigen::Vector3d& d) noexcept {
  // Horizontal field m_h = m - (m.d) d points to magnetic north, d x m to east; the body x axis
  // has north component m_h.x and east component (d x m).x (both scaled by |m_h|).
  const double east = d.y() * m.z() - d.z() * m.y();
  const double north = m.x() - m.dot(d) * d.x();
  return wrap_360(rad_to_deg(std::atan2(east, north)));
}

double wrap_360(double deg) noexcept {
  // Fast path for what atan2 and small sums give; fmod (slow) only for far-away values.
  double w = deg;
  if (w < 0.0 && w >= -360.0) {
    w += 360.0;
  } else if (w >= 360.0 && w < 720.0) {
    w -= 360.0;
  } else if (w < 0.0 || w >= 360.0) {
    w = std::fmod(w, 360.0);
    if (w < 0.0) w += 360.0;
  }
  return w >= 360.0 ? 0.0 : w;  // -1e-17 + 360 rounds to 360
}

double wrap_180(double deg) noexcept {
  const double w = wrap_360(deg);
  return w > 180.0 ? w - 360.0 : w;
}

double true_heading_deg(double magnetic_heading_deg, double declination_deg) noexcept {
  return wrap_360(magnetic_heading_deg + declination_deg);
}

}  // namespace cgw::calib
