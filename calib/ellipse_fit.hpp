// Ellipse through 2-D points: the numerically stable direct least-squares fit constrained to an
// ellipse (Fitzgibbon, Pilu & Fisher 1999, in Halir & Flusser's 1998 formulation), then a
// geometric refinement: Levenberg-Marquardt on the orthogonal distances, with every point's
// foot parameter t_i an unknown and eliminated through the Schur complement, so one step costs
// O(N). Units: the input's; angles radians.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

namespace cgw::calib {

struct EllipseFit {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double semi_major = 0.0;
  double semi_minor = 0.0;
  double angle_rad = 0.0;     // of the major axis from the first coordinate axis, (-pi/2, pi/2]
  double residual_rms = 0.0;  // RMS orthogonal distance
  int iterations = 0;         // accepted refinement steps
};

// The algebraic fit alone (nullopt when the points do not determine an ellipse).
std::optional<EllipseFit> fit_ellipse_algebraic(std::span<const Eigen::Vector2d> points);

// Algebraic fit, then geometric refinement (at most max_iterations steps).
std::optional<EllipseFit> fit_ellipse(std::span<const Eigen::Vector2d> points,
                                      int max_iterations = 50);

}  // namespace cgw::calib
