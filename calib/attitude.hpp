// Attitude conventions (docs/conventions.md): 3-2-1 yaw-pitch-roll of a frame with x forward,
// y right, z down; heading clockwise from north, pitch nose-up positive, roll right-side-down
// positive. A level body at heading psi measures m_b = (H cos psi, -H sin psi, V).
// Converts the compass's own (SENSOR) attitude into the carrier (BODY) attitude by composing
// with the mounting misalignment M: C_nav<-body = C_nav<-sensor * M.
#pragma once

#include <Eigen/Core>

#include "calib/misalignment.hpp"

namespace cgw::calib {

struct AttitudeDeg {
  double heading_deg = 0.0;  // [0, 360), clockwise from north (magnetic or true: the input's)
  double pitch_deg = 0.0;    // nose up positive, [-90, 90]
  double roll_deg = 0.0;     // right side down positive, (-180, 180]
};

struct TiltDeg {
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

// C_body<-nav = R1(roll) R2(pitch) R3(heading) (passive), angles in radians.
Eigen::Matrix3d body_from_nav(double heading_rad, double pitch_rad, double roll_rad) noexcept;

// Heading/pitch/roll of a C_body<-nav matrix (the inverse of body_from_nav).
AttitudeDeg attitude_from_body_from_nav(const Eigen::Matrix3d& body_from_nav) noexcept;

// The gravity (down) direction in a frame with the given pitch and roll (unit vector).
Eigen::Vector3d down_from_tilt(double pitch_rad, double roll_rad) noexcept;
// Pitch and roll of a frame in which the down direction is `down` (any length > 0).
TiltDeg tilt_from_down(const Eigen::Vector3d& down) noexcept;

// Carrier heading/pitch/roll from the compass's own heading/pitch/roll.
AttitudeDeg carrier_attitude_from_sensor(const Misalignment& m, const AttitudeDeg& sensor) noexcept;
// Carrier pitch/roll from the compass's own pitch/roll (heading does not matter for tilt).
TiltDeg carrier_tilt_from_sensor(const Misalignment& m, const TiltDeg& sensor) noexcept;

// Heading from a body-frame field and the body's down direction (tilt compensation: the field
// rotated back to the local level frame, heading = atan2(-m_level.y, m_level.x)), degrees [0, 360).
double tilt_compensated_heading_deg(const Eigen::Vector3d& field_body,
                                    const Eigen::Vector3d& down_body) noexcept;
// The same for a down direction already of unit length (skips the normalisation).
double heading_from_unit_down_deg(const Eigen::Vector3d& field_body,
                                  const Eigen::Vector3d& down_unit_body) noexcept;

// Wrap to [0, 360).
double wrap_360(double deg) noexcept;
// Wrap to (-180, 180].
double wrap_180(double deg) noexcept;
// True heading = magnetic heading + declination (east positive), wrapped to [0, 360).
double true_heading_deg(double magnetic_heading_deg, double declination_deg) noexcept;

}  // namespace cgw::calib
