// In-plane hard and soft iron (the "compass swing" correction, beyond the paper). After the tilt
// misalignment is removed, the horizontal (body x, y) components of a swing trace an ellipse:
// its centre is the in-plane hard iron, its shape the in-plane soft iron. The correction maps the
// ellipse back onto a circle:  h = soft_iron_correction * (m_b.xy - hard_iron_body_xy).
// Units: the input field's units; frame: body x, y (the swing plane).
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

#include "calib/ellipse_fit.hpp"

namespace cgw::calib {

struct InPlaneIron {
  Eigen::Vector2d hard_iron_body_xy = Eigen::Vector2d::Zero();  // ellipse centre, input units
  // Symmetric, positive definite; scaled so that the corrected circle has radius sqrt(a*b).
  Eigen::Matrix2d soft_iron_correction = Eigen::Matrix2d::Identity();
  double semi_major = 0.0;  // ellipse semi-axes, input units
  double semi_minor = 0.0;
  double major_axis_angle_rad = 0.0;  // from body x towards body y
  double residual_rms = 0.0;          // geometric (orthogonal) residual of the ellipse fit
  int refinement_iterations = 0;      // geometric refinement steps taken
};

// The in-plane correction applied to body-frame x, y components (z passes through).
Eigen::Vector3d apply_in_plane_iron(const InPlaneIron& iron,
                                    const Eigen::Vector3d& field_body) noexcept;

// The correction implied by an ellipse fitted to body x, y components.
InPlaneIron in_plane_iron_from_ellipse(const EllipseFit& e) noexcept;

// Fit the ellipse (algebraic, then geometric) to tilt-free body x, y components and convert it.
std::optional<InPlaneIron> fit_in_plane_iron(std::span<const Eigen::Vector2d> body_xy);

}  // namespace cgw::calib
