// The field disturbance detector: from the committed calibration's swing the gateway knows the
// local field as the compass sees it (its in-plane radius R and its component along body z,
// hence magnitude F0 = hypot(R, offset) and inclination I0 = atan2(offset, R)). A sample whose
// magnitude or inclination departs from those by more than a threshold set from the swing's own
// noise (k sigma, with floors for what the noise figure does not hold: residual soft iron, a
// tilt estimate) is disturbed; the flag is raised after `raise_samples` such samples in a row
// and cleared after `clear_samples` below `clear_ratio` of the thresholds (hysteresis). It also
// gives the heading's 1-sigma uncertainty: calibration sigma, noise and, while disturbed, the
// heading error the observed deviation vector could cause.
//
// Frames: SENSOR frame in, as the compass measures (docs/conventions.md). Units: the input's
// field unit (microtesla in the gateway), angles in degrees in the status. Pure.
#pragma once

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "calib/calibration_reference.hpp"
#include "calib/compensation.hpp"
#include "calib/misalignment.hpp"

namespace cgw::calib {

struct FieldDisturbanceSettings {
  double threshold_sigmas = 6.0;
  double magnitude_floor = 1.0;        // input units (uT)
  double inclination_floor_deg = 1.0;  // with the device's tilt
  // Without the tilt, the road's grade and banking (a few degrees, up to 6) show in the dip.
  double inclination_no_tilt_deg = 8.0;
  int raise_samples = 2;
  int clear_samples = 5;
  double clear_ratio = 0.7;
};

struct FieldDisturbanceStatus {
  bool disturbed = false;
  double magnitude_deviation = 0.0;        // measured - reference, input units
  double inclination_deviation_deg = 0.0;  // measured - reference
  std::uint32_t disturbances = 0;          // flags raised since start
  double heading_sigma_deg = 0.0;          // 1 sigma of the published heading
};

class FieldDisturbanceDetector {
 public:
  FieldDisturbanceDetector(FieldDisturbanceSettings settings,
                           CalibrationReference reference) noexcept;
  // A new committed calibration; the disturbance count is kept (it counts events, not states).
  void set_reference(const CalibrationReference& reference) noexcept;

  // One sample. `extra_heading_error_rad`: a further 1-sigma term the caller knows of (the
  // mount monitor's suspected shift, as heading error).
  const FieldDisturbanceStatus& add(const Eigen::Vector3d& field_sensor,
                                    const SensorTilt& tilt = {},
                                    double extra_heading_error_rad = 0.0) noexcept;
  const FieldDisturbanceStatus& status() const noexcept { return status_; }

  double magnitude_threshold() const noexcept;
  double inclination_threshold_deg(bool with_tilt) const noexcept;
  // Heading 1 sigma, radians, from the reference alone (no disturbance).
  double calibrated_heading_sigma_rad() const noexcept;

 private:
  FieldDisturbanceSettings s_;
  CalibrationReference ref_;
  Eigen::Vector3d n_ref_;
  Eigen::Vector3d centre_in_plane_;
  int over_ = 0;   // consecutive samples over the thresholds
  int under_ = 0;  // consecutive samples under clear_ratio of them
  FieldDisturbanceStatus status_;
};

// Heading error (1 sigma, radians) a mount error of sigma_alpha, sigma_beta causes, averaged
// over headings: the vertical field leaks into the horizontal by the tilt error, tan(I) each.
double heading_sigma_from_mount_rad(double inclination_rad, double sigma_alpha_rad,
                                    double sigma_beta_rad) noexcept;

}  // namespace cgw::calib
