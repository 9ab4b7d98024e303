// Coverage of a swing from the angles of its samples about the swing circle's centre. A gap
// between angularly consecutive samples wider than `max_contiguous_gap_deg` counts as not
// covered; everything else is covered. So 720 samples on a full circle cover 360 degrees, and a
// 60-degree arc covers 60 degrees wherever it starts.
#pragma once

#include <span>

namespace cgw::calib {

struct ArcCoverage {
  double coverage_deg = 0.0;       // [0, 360]
  double largest_gap_deg = 360.0;  // [0, 360]
};

// Angles in radians, any range, any order.
ArcCoverage measure_coverage(std::span<const double> angles_rad, double max_contiguous_gap_deg);

}  // namespace cgw::calib
