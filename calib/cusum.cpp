#include "calib/cusum.hpp"

#include <algorithm>
#include <cmath>

namespace cgw::calib {

bool TwoSidedCusum::add(double z) noexcept {
  if (!std::isfinite(z)) return alarm();
  upper_ = std::max(0.0, upper_ + z - s_.reference_k);
  lower_ = std::max(0.0, lower_ - z - s_.reference_k);
  return alarm();
}

double cusum_one_sided_arl(const CusumSettings& s, double mean) noexcept {
  const double d = mean - s.reference_k;
  const double b = s.threshold_h + 1.166;
  if (std::abs(d) < 1e-9) return b * b;  // the limit d -> 0
  return (std::exp(-2.0 * d * b) + 2.0 * d * b - 1.0) / (2.0 * d * d);
}

double cusum_false_alarm_arl(const CusumSettings& s, int two_sided_tests) noexcept {
  const double one = cusum_one_sided_arl(s, 0.0);
  return one / (2.0 * static_cast<double>(std::max(1, two_sided_tests)));
}

}  // namespace cgw::calib
