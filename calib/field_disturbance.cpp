#include "calib/field_disturbance.hpp"

#include <algorithm>
#include <cmath>

#include "calib/mount_monitor.hpp"
#include "calib/units.hpp"

namespace cgw::calib {

double heading_sigma_from_mount_rad(double inclination_rad, double sigma_alpha_rad,
                                    double sigma_beta_rad) noexcept {
  const double rms =
      std::sqrt(0.5 * (sigma_alpha_rad * sigma_alpha_rad + sigma_beta_rad * sigma_beta_rad));
  return std::abs(std::tan(inclination_rad)) * rms;
}

FieldDisturbanceDetector::FieldDisturbanceDetector(FieldDisturbanceSettings settings,
                                                   CalibrationReference reference) noexcept
    : s_(settings) {
  set_reference(reference);
}

void FieldDisturbanceDetector::set_reference(const CalibrationReference& reference) noexcept {
  ref_ = reference;
  n_ref_ = body_z_in_sensor(reference.misalignment);
  // Only the in-plane part of the centre is hard iron we can remove; its part along n cannot be
  // told from the vertical field, and the reference (plane_offset) holds it the same way.
  centre_in_plane_ =
      reference.circle_centre_sensor - n_ref_ * n_ref_.dot(reference.circle_centre_sensor);
  over_ = under_ = 0;
  const std::uint32_t count = status_.disturbances;
  status_ = {};
  status_.disturbances = count;
  status_.heading_sigma_deg = rad_to_deg(calibrated_heading_sigma_rad());
}

double FieldDisturbanceDetector::magnitude_threshold() const noexcept {
  return std::max(s_.threshold_sigmas * ref_.noise_sigma, s_.magnitude_floor);
}

double FieldDisturbanceDetector::inclination_threshold_deg(bool with_tilt) const noexcept {
  const double f0 = ref_.magnitude();
  const double noise_deg = f0 > 0.0 ? rad_to_deg(s_.threshold_sigmas * ref_.noise_sigma / f0) : 0.0;
  return std::max(noise_deg, with_tilt ? s_.inclination_floor_deg : s_.inclination_no_tilt_deg);
}

double FieldDisturbanceDetector::calibrated_heading_sigma_rad() const noexcept {
  const double mount = heading_sigma_from_mount_rad(ref_.inclination_rad(), ref_.sigma_alpha_rad,
                                                    ref_.sigma_beta_rad);
  const double noise = ref_.radius > 0.0 ? ref_.noise_sigma / ref_.radius : 0.0;
  return std::hypot(mount, noise);
}

const FieldDisturbanceStatus& FieldDisturbanceDetector::add(
    const Eigen::Vector3d& field_sensor, const SensorTilt& tilt,
    double extra_heading_error_rad) noexcept {
  if (!field_sensor.allFinite()) return status_;
  const Eigen::Vector3d f = field_sensor - centre_in_plane_;
  const double magnitude = f.norm();
  if (!(magnitude > 0.0)) return status_;
  const std::optional<Eigen::Vector3d> down = sensor_down(tilt);
  const Eigen::Vector3d d = down ? *down : n_ref_;
  const double inclination = std::asin(std::clamp(d.dot(f) / magnitude, -1.0, 1.0));
  status_.magnitude_deviation = magnitude - ref_.magnitude();
  status_.inclination_deviation_deg = rad_to_deg(inclination - ref_.inclination_rad());

  const double mag_ratio = std::abs(status_.magnitude_deviation) / magnitude_threshold();
  const double inc_ratio =
      std::abs(status_.inclination_deviation_deg) / inclination_threshold_deg(down.has_value());
  const double ratio = std::max(mag_ratio, inc_ratio);
  if (ratio > 1.0) {
    ++over_;
    under_ = 0;
  } else if (ratio < s_.clear_ratio) {
    ++under_;
    over_ = 0;
  } else {
    over_ = under_ = 0;  // in the hysteresis band: the flag keeps its state
  }
  if (!status_.disturbed && over_ >= s_.raise_samples) {
    status_.disturbed = true;
    ++status_.disturbances;
  } else if (status_.disturbed && under_ >= s_.clear_samples) {
    status_.disturbed = false;
  }

  double sigma2 = calibrated_heading_sigma_rad();
  sigma2 = sigma2 * sigma2 + extra_heading_error_rad * extra_heading_error_rad;
  if (status_.disturbed && ref_.radius > 0.0) {
    // The disturbing field is at least the deviation vector seen (its part along the field and
    // across it in the vertical plane); all of it may lie across the horizontal field.
    const double across = ref_.magnitude() * deg_to_rad(status_.inclination_deviation_deg);
    const double dev = std::hypot(status_.magnitude_deviation, across);
    const double e = std::atan2(dev, ref_.radius);
    sigma2 += e * e;
  }
  status_.heading_sigma_deg = rad_to_deg(std::sqrt(sigma2));
  return status_;
}

}  // namespace cgw::calib
