// The seed paper's estimator (its section 2.2) in our convention (docs/conventions.md): ordinary
// least-squares slopes of Z on X and of Z on Y give alpha = -atan(dZ/dX), beta = -atan(dZ/dY);
// the data are compensated with the sum so far and fitted again; the increments are summed
// until they fall below a tolerance or a maximum count is reached. Kept as the paper wrote it,
// as a reference and for comparison with the plane fit: it is exact only for a full, uniform,
// noise-free circle in the limit of many iterations. Angles radians.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "calib/calibration_result.hpp"
#include "calib/misalignment.hpp"

namespace cgw::calib {

// How the data are compensated between iterations: the exact inverse M^T (what we run), or the
// paper's small-angle Eq. 2 (only to reproduce its biased figures).
enum class PaperCompensation { exact, small_angle };

struct PaperFit {
  Misalignment misalignment;         // sum of the increments
  std::vector<IterationStep> steps;  // every iteration's increment
  bool converged = false;            // both increments of the last step below tolerance
  // 1 sigma from the last regression on the compensated data: s / sqrt(S_xx) per slope, where
  // s is the regression's residual standard deviation; this grows when the model misfits (a
  // partial arc) as well as with noise.
  double sigma_alpha_rad = 0.0;
  double sigma_beta_rad = 0.0;
};

// Needs at least 3 points with spread in X and Y; otherwise returns a fit with no steps.
PaperFit fit_paper(std::span<const Eigen::Vector3d> points, int max_iterations,
                   double tolerance_rad, PaperCompensation compensation = PaperCompensation::exact);

}  // namespace cgw::calib
