#include "calib/calibration_reference.hpp"

#include <cmath>

namespace cgw::calib {

double CalibrationReference::magnitude() const noexcept {
  return std::hypot(radius, plane_offset);
}

double CalibrationReference::inclination_rad() const noexcept {
  return std::atan2(plane_offset, radius);
}

CalibrationReference calibration_reference(const CalibrationResult& r) noexcept {
  CalibrationReference f;
  f.misalignment = r.misalignment;
  f.sigma_alpha_rad = r.sigma_alpha_rad;
  f.sigma_beta_rad = r.sigma_beta_rad;
  f.circle_centre_sensor = r.circle_centre_sensor;
  f.radius = r.radius;
  f.plane_offset = r.plane_offset;
  f.noise_sigma = r.noise_sigma;
  return f;
}

}  // namespace cgw::calib
