// Classic marine deviation coefficients of a compass swing, in degrees:
//     deviation(h) = A + B sin h + C cos h + D sin 2h + E cos 2h,
// h the compass (uncorrected) heading, deviation = magnetic heading - compass heading (east
// positive). B..E follow from the in-plane iron ellipse; A (a constant heading offset: lubber
// line / mounting yaw) is not observable from a swing alone and needs a reference heading.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

#include "calib/in_plane_iron.hpp"

namespace cgw::calib {

struct DeviationCoefficients {
  std::optional<double> a_deg;  // only with reference headings
  double b_deg = 0.0;
  double c_deg = 0.0;
  double d_deg = 0.0;
  double e_deg = 0.0;
  double peak_error_before_deg = 0.0;  // predicted peak heading error without the iron correction
  double peak_error_after_deg = 0.0;   // predicted peak heading error with it
};

// B..E by a least-squares Fourier fit of the deviation the iron model predicts over the whole
// circle (heading from body x, y, level swing). peak_error_before: the largest deviation of
// that curve (without A). peak_error_after: what the ellipse model cannot remove, estimated
// from the corrected samples: the first four harmonics of their radial residual (each harmonic
// of amplitude a_k shifts heading by up to a_k / R) plus three times the 1-sigma uncertainty of
// the fitted centre. A, when `ref_heading_magnetic_deg` has values (parallel to `body_xy`, or
// empty), is the mean of reference minus compass heading less the B..E curve.
DeviationCoefficients deviation_coefficients(
    const InPlaneIron& iron, std::span<const Eigen::Vector2d> body_xy,
    std::span<const std::optional<double>> ref_heading_magnetic_deg);

// The deviation curve: A (0 when absent) + B sin h + C cos h + D sin 2h + E cos 2h, degrees.
double deviation_at_deg(const DeviationCoefficients& d, double compass_heading_deg) noexcept;

}  // namespace cgw::calib
