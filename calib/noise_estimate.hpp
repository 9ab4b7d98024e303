// Sample-to-sample noise of a series taken in time order, from its second differences: for white
// noise of standard deviation sigma, x[i+1] - 2 x[i] + x[i-1] has standard deviation
// sigma * sqrt(6), while a smooth signal (a slow wobble, a constant) contributes almost nothing.
// The median absolute value makes it robust to a few steps (a sensor that moved once).
// Used to tell "not planar" (smooth out-of-plane motion) from noise. Units: the series'.
#pragma once

#include <span>

namespace cgw::calib {

// 0 for fewer than 3 values.
double sequential_noise_sigma(std::span<const double> series);

}  // namespace cgw::calib
