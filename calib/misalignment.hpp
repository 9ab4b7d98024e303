// The installation (misalignment) model of the seed paper, in the convention of
// docs/conventions.md: the sensor frame s is the body (carrier) frame b turned by alpha about y,
// then by beta about x,
//
//     m_s = M(alpha, beta) * m_b,     M(alpha, beta) = Rx(beta) * Ry(alpha),
//
// and the exact compensation is m_b = M^T * m_s. Frames: body x forward, y right, z down.
// Angles are radians here (degrees only at the user-facing edges); field vectors may be in any
// unit, the model is linear.
#pragma once

#include <Eigen/Core>

namespace cgw::calib {

// The two tilt misalignment angles of the mounting. A rotation about body z (a yaw offset) is not
// part of this model: a swing cannot observe it (docs/conventions.md).
struct Misalignment {
  double alpha_rad = 0.0;  // about body y: tilts sensor X towards body Z
  double beta_rad = 0.0;   // about body x: tilts sensor Y towards body Z

  friend bool operator==(const Misalignment&, const Misalignment&) = default;
};

// Ry(alpha) and Rx(beta) exactly as printed in docs/conventions.md (passive rotations).
Eigen::Matrix3d rotation_y(double angle_rad) noexcept;
Eigen::Matrix3d rotation_x(double angle_rad) noexcept;

// M(alpha, beta) = Rx(beta) * Ry(alpha): maps a body-frame vector to the sensor frame.
Eigen::Matrix3d sensor_from_body(const Misalignment& m) noexcept;

// m_s = M * m_b.
Eigen::Vector3d to_sensor_frame(const Misalignment& m, const Eigen::Vector3d& v_body) noexcept;

// m_b = M^T * m_s: the exact compensation.
Eigen::Vector3d to_body_frame(const Misalignment& m, const Eigen::Vector3d& v_sensor) noexcept;

// The paper's small-angle compensation (its Eq. 2 rewritten in our convention):
//     m_b ~= [1 0 -a; 0 1 -b; a b 1] * m_s.
// Valid only for the paper's stated range (about +-20 arc-minutes); offered for comparison.
Eigen::Matrix3d small_angle_body_from_sensor(const Misalignment& m) noexcept;
Eigen::Vector3d to_body_frame_small_angle(const Misalignment& m,
                                          const Eigen::Vector3d& v_sensor) noexcept;

// Body z in the sensor frame, n = M e_z = (sin a, cos a sin b, cos a cos b): the normal of the
// plane a swing about body z traces.
Eigen::Vector3d body_z_in_sensor(const Misalignment& m) noexcept;
// The inverse: alpha = asin(n_x), beta = atan2(n_y, n_z) for a unit-or-not n with n_z > 0.
Misalignment misalignment_from_body_z(const Eigen::Vector3d& n_sensor) noexcept;

}  // namespace cgw::calib
