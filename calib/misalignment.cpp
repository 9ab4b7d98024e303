#include "calib/misalignment.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace cgw::calib {

Eigen::Matrix3d rotation_y(double a) noexcept {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0.0, s,     //
      0.0, 1.0, 0.0,  //
      -s, 0.0, c;
  return r;
}

Eigen::Matrix3d rotation_x(double b) noexcept {
  const double c = std::cos(b);
  const double s = std::sin(b);
  Eigen::Matrix3d r;
  r << 1.0, 0.0, 0.0,  //
      0.0, c, s,       //
      0.0, -s, c;
  return r;
}

Eigen::Matrix3d sensor_from_body(const Misalignment& m) noexcept {
  return rotation_x(m.beta_rad) * rotation_y(m.alpha_rad);
}

Eigen::Vector3d to_sensor_frame(const Misalignment& m, const Eigen::Vector3d& v_body) noexcept {
  return sensor_from_body(m) * v_body;
}

Eigen::Vector3d to_body_frame(const Misalignment& m, const Eigen::Vector3d& v_sensor) noexcept {
  return sensor_from_body(m).transpose() * v_sensor;
}

Eigen::Matrix3d small_angle_body_from_sensor(const Misalignment& m) noexcept {
  Eigen::Matrix3d r;
  r << 1.0, 0.0, -m.alpha_rad,  //
      0.0, 1.0, -m.beta_rad,    //
      m.alpha_rad, m.beta_rad, 1.0;
  return r;
}

Eigen::Vector3d to_body_frame_small_angle(const Misalignment& m,
                                          const Eigen::Vector3d& v_sensor) noexcept {
  return small_angle_body_from_sensor(m) * v_sensor;
}

Eigen::Vector3d body_z_in_sensor(const Misalignment& m) noexcept {
  const double ca = std::cos(m.alpha_rad);
  return {std::sin(m.alpha_rad), ca * std::sin(m.beta_rad), ca * std::cos(m.beta_rad)};
}

Misalignment misalignment_from_body_z(const Eigen::Vector3d& n_sensor) noexcept {
  const Eigen::Vector3d n = n_sensor.normalized();
  // atan2 of x against the y-z length is asin(n_x), but exact also when n is not quite unit.
  return {std::atan2(n.x(), std::hypot(n.y(), n.z())), std::atan2(n.y(), n.z())};
}

}  // namespace cgw::calib
