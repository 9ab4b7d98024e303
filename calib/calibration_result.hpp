// The result of a misalignment calibration (calib/estimate.hpp): the tilt misalignment with its
// 1-sigma uncertainty, the diagnostics behind the verdict, and the optional in-plane iron and
// accelerometer cross-check. Angles in radians (degrees only at the user-facing edges); lengths
// (radius, plane offset, residual) in the input field's units; vectors in the SENSOR frame
// unless named otherwise (docs/conventions.md).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "calib/accel_check.hpp"
#include "calib/deviation.hpp"
#include "calib/estimator_options.hpp"
#include "calib/in_plane_iron.hpp"
#include "calib/misalignment.hpp"
#include "calib/quality.hpp"
#include "calib/reason.hpp"

namespace cgw::calib {

// One estimation step. `plane` has exactly one (the whole answer); `paper` one per iteration,
// each the increment found on the data compensated with the sum of the previous ones.
struct IterationStep {
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
};

struct CalibrationResult {
  Method method = Method::plane;
  Misalignment misalignment;     // radians
  double sigma_alpha_rad = 0.0;  // 1 sigma, from the residuals and the geometry of the data
  double sigma_beta_rad = 0.0;

  std::size_t samples = 0;       // samples used (finite ones)
  double coverage_deg = 0.0;     // swing angle covered, measured about the fitted circle centre
  double largest_gap_deg = 0.0;  // largest angular gap between consecutive samples
  double radius = 0.0;           // in-plane radius R of the fitted circle (input units)
  double plane_offset = 0.0;     // n . m on the plane: vertical field + hard iron along n
  double residual_rms = 0.0;     // out-of-plane residual RMS (input units)
  double noise_sigma = 0.0;      // noise along the normal: sample-to-sample or quantisation floor
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // body z in the sensor frame, unit
  Eigen::Vector3d circle_centre_sensor = Eigen::Vector3d::Zero();  // centre of the swing circle

  Quality quality = Quality::rejected;
  std::vector<Reason> reasons;  // empty when good

  std::vector<IterationStep> iterations;

  std::optional<InPlaneIron> in_plane_iron;        // when coverage allowed an ellipse fit
  std::optional<DeviationCoefficients> deviation;  // with in_plane_iron
  std::optional<AccelCheck> accel_check;           // when samples carried pitch/roll or accel

  bool has(Reason r) const noexcept {
    for (Reason x : reasons) {
      if (x == r) return true;
    }
    return false;
  }
};

}  // namespace cgw::calib
