#include "calib/accel_check.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "calib/attitude.hpp"
#include "calib/units.hpp"

namespace cgw::calib {

std::optional<Eigen::Vector3d> sample_down_sensor(const CalibrationSample& s) noexcept {
  if (s.accel_sensor && s.accel_sensor->allFinite() && s.accel_sensor->squaredNorm() > 0.0) {
    return Eigen::Vector3d(-s.accel_sensor->normalized());  // specific force points up
  }
  if (s.pitch_sensor_deg && s.roll_sensor_deg && std::isfinite(*s.pitch_sensor_deg) &&
      std::isfinite(*s.roll_sensor_deg)) {
    return down_from_tilt(deg_to_rad(*s.pitch_sensor_deg), deg_to_rad(*s.roll_sensor_deg));
  }
  return std::nullopt;
}

std::optional<AccelCheck> accel_cross_check(std::span<const CalibrationSample> samples,
                                            const Misalignment& magnetic) noexcept {
  // The mean of unit down vectors: on a level swing every one is body z; on a full uniform swing
  // on a sloped flat surface they trace a cone about body z whose mean is its axis.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const auto& s : samples) {
    if (const auto d = sample_down_sensor(s)) {
      sum += *d;
      ++n;
    }
  }
  if (n == 0 || !(sum.squaredNorm() > 0.0)) return std::nullopt;
  Eigen::Vector3d mean = sum.normalized();
  AccelCheck check;
  check.samples = n;
  check.misalignment = misalignment_from_body_z(mean);
  check.delta_alpha_rad = check.misalignment.alpha_rad - magnetic.alpha_rad;
  check.delta_beta_rad = check.misalignment.beta_rad - magnetic.beta_rad;
  const Eigen::Vector3d mag_n = body_z_in_sensor(magnetic);
  check.angle_between_rad = std::atan2(mean.cross(mag_n).norm(), mean.dot(mag_n));
  return check;
}

}  // namespace cgw::calib
