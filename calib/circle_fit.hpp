// Circle through 2-D points (the in-plane coordinates of a swing): an algebraic (Kasa) fit for
// the start, then Gauss-Newton on the geometric distance, which removes the Kasa fit's bias on
// short noisy arcs. Units: the input's.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

namespace cgw::calib {

struct CircleFit {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double residual_rms = 0.0;  // RMS of |p - centre| - radius
};

// nullopt for fewer than 3 points or collinear points.
std::optional<CircleFit> fit_circle(std::span<const Eigen::Vector2d> points) noexcept;

}  // namespace cgw::calib
