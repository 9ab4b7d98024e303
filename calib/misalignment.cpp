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

}  // namespace cgw::calib
