// Sample-to-sample noise of a series taken in time order, from its second differences: for white
// noise of standard deviation sigma, x[i+1] - 2 x[i] + x[i-1] has standard deviation
// sigma * sqrt(6), while a smooth signal (a slow wobble, a constant) contributes almost nothing.
// The median absolute value makes it robust to a few steps (a sensor that moved once).
// Used to tell "not planar" (smooth out-of-plane motion) from noise. Units: the series'.
#pragma once

#include <span>

#include <Eigen/Core>

namespace cgw::calib {

// 0 for fewer than 3 values.
double sequential_noise_sigma(std::span<const double> series);

// The noise that quantisation alone implies, LSB / sqrt(12), with the LSB estimated as the
// smallest non-zero step between consecutive samples on any axis (the largest such step over
// the three axes). On quantised data whose noise is below one LSB the sequential estimate sees
// mostly zeros while the quantisation error itself, slowly varying as the carrier turns, shows
// as an out-of-plane residual; this is the floor that keeps not_planar from mistaking it for
// non-planar motion. Negligible for unquantised or finely printed data.
double quantisation_sigma(std::span<const Eigen::Vector3d> points);

}  // namespace cgw::calib
