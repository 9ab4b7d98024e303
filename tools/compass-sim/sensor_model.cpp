#include "tools/compass-sim/sensor_model.hpp"

#include <cmath>
#include <numbers>

namespace cgw::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrap360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  return w >= 360.0 ? 0.0 : w;
}

}  // namespace

Eigen::Matrix3d r1(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, c, s, 0, -s, c;
  return m;
}

Eigen::Matrix3d r2(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, 0, -s, 0, 1, 0, s, 0, c;
  return m;
}

Eigen::Matrix3d r3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

double levelled_heading_deg(const Eigen::Vector3d& field, double pitch_deg, double roll_deg) {
  const Eigen::Vector3d level =
      r2(pitch_deg * kDeg).transpose() * r1(roll_deg * kDeg).transpose() * field;
  return wrap360(std::atan2(-level.y(), level.x()) / kDeg);
}

SensorModel::SensorModel(EarthField field, Mounting mounting, SensorErrors errors,
                         std::uint64_t seed)
    : field_(field),
      mounting_(mounting),
      errors_(errors),
      sensor_from_body_(calib::sensor_from_body(mounting.tilt) * r3(mounting.yaw_offset_rad)),
      rng_(seed) {}

void SensorModel::set_tilt_misalignment(const calib::Misalignment& tilt) noexcept {
  mounting_.tilt = tilt;
  sensor_from_body_ = calib::sensor_from_body(tilt) * r3(mounting_.yaw_offset_rad);
}

TruthState SensorModel::truth(const CarrierPose& pose,
                              const Eigen::Vector3d& disturbance_nav_uT) const {
  const Eigen::Matrix3d c_bn = r3(pose.rotation_deg * kDeg) * r1(pose.plane_roll_deg * kDeg) *
                               r2(pose.plane_pitch_deg * kDeg);
  const double d = field_.declination_deg * kDeg;
  const Eigen::Vector3d m_n(field_.horizontal_uT * std::cos(d), field_.horizontal_uT * std::sin(d),
                            field_.vertical_uT);
  TruthState t;
  t.pitch_deg = -std::asin(std::clamp(c_bn(0, 2), -1.0, 1.0)) / kDeg;
  t.roll_deg = std::atan2(c_bn(1, 2), c_bn(2, 2)) / kDeg;
  t.heading_true_deg = wrap360(std::atan2(c_bn(0, 1), c_bn(0, 0)) / kDeg);
  t.field_body_uT = c_bn * (m_n + disturbance_nav_uT);
  t.alpha_deg = mounting_.tilt.alpha_rad / kDeg;
  t.beta_deg = mounting_.tilt.beta_rad / kDeg;
  t.disturbance_uT = disturbance_nav_uT.norm();
  t.field_sensor_uT =
      errors_.soft_iron * (sensor_from_body_ * t.field_body_uT) + errors_.hard_iron_uT;
  t.accel_sensor_g = sensor_from_body_ * (c_bn * Eigen::Vector3d(0.0, 0.0, -1.0));
  return t;
}

DeviceReading SensorModel::read(const TruthState& truth) {
  DeviceReading r;
  const Eigen::Vector3d f = truth.accel_sensor_g;
  const double pitch = std::atan2(f.x(), std::hypot(f.y(), f.z())) / kDeg;
  const double roll = std::atan2(-f.y(), -f.z()) / kDeg;
  // Draw in a fixed order (field x, y, z, pitch, roll) so a seed fixes the whole sequence.
  Eigen::Vector3d noise;
  for (int i = 0; i < 3; ++i)
    noise[i] = unit_normal_(rng_) * errors_.field_noise_uT;
  const double pitch_noise = unit_normal_(rng_) * errors_.angle_noise_deg;
  const double roll_noise = unit_normal_(rng_) * errors_.angle_noise_deg;

  r.field_sensor_uT = truth.field_sensor_uT + noise;
  r.pitch_deg = pitch + pitch_noise;
  r.roll_deg = roll + roll_noise;
  if (r.roll_deg > 180.0) r.roll_deg -= 360.0;
  if (r.roll_deg < -180.0) r.roll_deg += 360.0;
  const double p = r.pitch_deg * kDeg, q = r.roll_deg * kDeg;
  r.accel_sensor_g =
      Eigen::Vector3d(std::sin(p), -std::cos(p) * std::sin(q), -std::cos(p) * std::cos(q));
  r.heading_magnetic_deg = levelled_heading_deg(r.field_sensor_uT, r.pitch_deg, r.roll_deg);
  return r;
}

}  // namespace cgw::sim
