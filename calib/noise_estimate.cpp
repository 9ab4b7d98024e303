#include "calib/noise_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cgw::calib {

double sequential_noise_sigma(std::span<const double> series) {
  if (series.size() < 3) return 0.0;
  std::vector<double> d;
  d.reserve(series.size() - 2);
  for (std::size_t i = 1; i + 1 < series.size(); ++i) {
    d.push_back(std::abs(series[i + 1] - 2.0 * series[i] + series[i - 1]));
  }
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  // median |N(0, s^2)| = 0.674490 s, and s = sigma sqrt(6).
  return *mid / (0.674489750196082 * std::sqrt(6.0));
}

double quantisation_sigma(std::span<const Eigen::Vector3d> points) {
  double lsb = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    double smallest = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) {
      const double step = std::abs(points[i](axis) - points[i - 1](axis));
      if (step > 0.0 && (smallest == 0.0 || step < smallest)) smallest = step;
    }
    lsb = std::max(lsb, smallest);
  }
  return lsb / std::sqrt(12.0);
}

}  // namespace cgw::calib
