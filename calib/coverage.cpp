#include "calib/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "calib/attitude.hpp"
#include "calib/units.hpp"

namespace cgw::calib {

ArcCoverage measure_coverage(std::span<const double> angles_rad, double max_contiguous_gap_deg) {
  ArcCoverage cov;
  if (angles_rad.empty()) return cov;
  std::vector<double> deg;
  deg.reserve(angles_rad.size());
  for (double a : angles_rad)
    deg.push_back(wrap_360(rad_to_deg(a)));
  std::sort(deg.begin(), deg.end());
  double uncovered = 0.0;
  double largest = 0.0;
  for (std::size_t i = 0; i < deg.size(); ++i) {
    const double next = i + 1 < deg.size() ? deg[i + 1] : deg.front() + 360.0;
    const double gap = next - deg[i];
    largest = std::max(largest, gap);
    if (gap > max_contiguous_gap_deg) uncovered += gap;
  }
  cov.largest_gap_deg = std::min(largest, 360.0);
  cov.coverage_deg = std::clamp(360.0 - uncovered, 0.0, 360.0);
  return cov;
}

}  // namespace cgw::calib
