// Test helper: synthetic calibration swings in the convention of docs/conventions.md. A carrier
// turns about its own z axis through headings psi_i; in the body frame the field is
// (R cos psi, -R sin psi, V) (R: field component in the swing plane, V: along the axis), then
// optional in-plane soft iron S and hard iron h (body frame), then the mounting M(alpha, beta)
// into the sensor frame, then isotropic Gaussian noise. An accelerometer on a level swing reads
// the specific force (0, 0, -1) g in the body frame.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "calib/calibration_sample.hpp"
#include "calib/misalignment.hpp"
#include "calib/units.hpp"

namespace cgw::calib::test {

struct SwingSpec {
  Misalignment mounting;
  double radius = 200.0;  // R, field in the swing plane
  double axial = 400.0;   // V, field along the swing axis (body z)
  Eigen::Vector3d hard_iron_body = Eigen::Vector3d::Zero();
  Eigen::Matrix2d soft_iron_body = Eigen::Matrix2d::Identity();  // in-plane distortion
  double start_deg = 0.0;
  double span_deg = 360.0;
  std::size_t samples = 720;
  bool uneven_speed = false;  // heading advances as t + 0.35 sin(3t)-style warping
  bool closed = true;         // a full circle does not repeat its first heading
  double noise = 0.0;         // 1 sigma per sensor axis
  double accel_noise = 0.0;   // 1 sigma per axis, in g
  bool with_accel = false;
  bool with_tilt = false;  // sensor pitch/roll from the (noisy) accelerometer
  bool with_ref_heading = false;
  double ref_heading_offset_deg = 0.0;  // reference = true heading + offset (a yaw offset)
  unsigned seed = 1;
};

// The seed paper's simulation (its section 1.4): alpha 5, beta 10 deg, a full uniform circle
// (H 30, V 40, 360 samples; the paper's figures do not depend on these).
inline SwingSpec paper_simulation_spec() {
  SwingSpec s;
  s.mounting = {deg_to_rad(5.0), deg_to_rad(10.0)};
  s.radius = 30.0;
  s.axial = 40.0;
  s.samples = 360;
  return s;
}

inline double heading_at(const SwingSpec& s, std::size_t i) {
  const double n = static_cast<double>(s.samples);
  const bool full = s.closed && s.span_deg >= 360.0;
  const double f = static_cast<double>(i) / (full ? n : std::max(1.0, n - 1.0));
  double w = f;
  if (s.uneven_speed) {
    // Monotonic warp (derivative > 0.09): the turn rate varies by a factor of about 20.
    w = f + 0.06 * std::sin(2.0 * std::numbers::pi * f) * (1.0 - f) +
        0.025 * std::sin(6.0 * std::numbers::pi * f);
  }
  return s.start_deg + s.span_deg * w;
}

inline std::vector<CalibrationSample> simulate_swing(const SwingSpec& s) {
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Matrix3d m = sensor_from_body(s.mounting);
  std::vector<CalibrationSample> out;
  out.reserve(s.samples);
  for (std::size_t i = 0; i < s.samples; ++i) {
    const double psi_deg = heading_at(s, i);
    const double psi = deg_to_rad(psi_deg);
    Eigen::Vector3d b(s.radius * std::cos(psi), -s.radius * std::sin(psi), s.axial);
    b.head<2>() = s.soft_iron_body * b.head<2>();
    b += s.hard_iron_body;
    CalibrationSample cs;
    cs.field_sensor = m * b;
    if (s.noise > 0.0) {
      cs.field_sensor += s.noise * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    }
    if (s.with_accel || s.with_tilt) {
      Eigen::Vector3d f = m * Eigen::Vector3d(0.0, 0.0, -1.0);
      if (s.accel_noise > 0.0) {
        f += s.accel_noise * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      }
      if (s.with_accel) cs.accel_sensor = f;
      if (s.with_tilt) {
        const Eigen::Vector3d d = -f.normalized();
        cs.pitch_sensor_deg = rad_to_deg(std::atan2(-d.x(), std::hypot(d.y(), d.z())));
        cs.roll_sensor_deg = rad_to_deg(std::atan2(d.y(), d.z()));
      }
    }
    if (s.with_ref_heading) {
      double h = std::fmod(psi_deg + s.ref_heading_offset_deg, 360.0);
      cs.ref_heading_magnetic_deg = h < 0.0 ? h + 360.0 : h;
    }
    cs.time_s = static_cast<double>(i) * 0.1;
    out.push_back(cs);
  }
  return out;
}

inline std::vector<Eigen::Vector3d> fields_of(const std::vector<CalibrationSample>& samples) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(samples.size());
  for (const auto& s : samples)
    out.push_back(s.field_sensor);
  return out;
}

}  // namespace cgw::calib::test
