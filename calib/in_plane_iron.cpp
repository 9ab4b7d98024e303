#include "calib/in_plane_iron.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace cgw::calib {

Eigen::Vector3d apply_in_plane_iron(const InPlaneIron& iron,
                                    const Eigen::Vector3d& field_body) noexcept {
  Eigen::Vector3d out = field_body;
  out.head<2>() = iron.soft_iron_correction * (field_body.head<2>() - iron.hard_iron_body_xy);
  return out;
}

InPlaneIron in_plane_iron_from_ellipse(const EllipseFit& e) noexcept {
  InPlaneIron iron;
  iron.hard_iron_body_xy = e.centre;
  iron.semi_major = e.semi_major;
  iron.semi_minor = e.semi_minor;
  iron.major_axis_angle_rad = e.angle_rad;
  iron.residual_rms = e.residual_rms;
  iron.refinement_iterations = e.iterations;
  // W = Q diag(r/a, r/b) Q^T with r = sqrt(a b): symmetric (no rotation, which a swing cannot
  // observe), mapping the ellipse onto a circle of the same area.
  const double r = std::sqrt(e.semi_major * e.semi_minor);
  Eigen::Matrix2d q;
  q << std::cos(e.angle_rad), -std::sin(e.angle_rad), std::sin(e.angle_rad), std::cos(e.angle_rad);
  iron.soft_iron_correction =
      q * Eigen::Vector2d(r / e.semi_major, r / e.semi_minor).asDiagonal() * q.transpose();
  return iron;
}

std::optional<InPlaneIron> fit_in_plane_iron(std::span<const Eigen::Vector2d> body_xy) {
  const auto e = fit_ellipse(body_xy);
  if (!e) return std::nullopt;
  return in_plane_iron_from_ellipse(*e);
}

}  // namespace cgw::calib
