// A two-sided CUSUM on a standardized series (z ~ N(0, 1) while nothing has changed): the
// sequential test the mount monitor runs on its independent blocks (calib/mount_monitor.hpp).
// Page's recursions S+ = max(0, S+ + z - k), S- = max(0, S- - z - k) alarm when either exceeds
// h. k is half the shift (in sigma units) the test is tuned for. The false-alarm rate follows
// from k and h through Siegmund's approximation of the in-control average run length. Pure.
#pragma once

namespace cgw::calib {

struct CusumSettings {
  double reference_k = 0.5;  // half the design shift, sigma units
  double threshold_h = 10.0;
};

class TwoSidedCusum {
 public:
  explicit TwoSidedCusum(CusumSettings s = {}) noexcept : s_(s) {}
  // One standardized observation; returns alarm().
  bool add(double z) noexcept;
  bool alarm() const noexcept { return upper_ > s_.threshold_h || lower_ > s_.threshold_h; }
  double upper() const noexcept { return upper_; }
  double lower() const noexcept { return lower_; }
  // The larger of the two statistics (how close to an alarm).
  double statistic() const noexcept { return upper_ > lower_ ? upper_ : lower_; }
  void reset() noexcept { upper_ = lower_ = 0.0; }

 private:
  CusumSettings s_;
  double upper_ = 0.0;
  double lower_ = 0.0;
};

// Siegmund's approximation of the average run length of ONE one-sided CUSUM (k, h) on
// N(mean, 1) observations: ARL = (exp(-2 d b) + 2 d b - 1) / (2 d^2), d = mean - k,
// b = h + 1.166. With mean = 0 it is the in-control ARL (observations per false alarm).
double cusum_one_sided_arl(const CusumSettings& s, double mean) noexcept;

// Observations per false alarm of `tests` independent two-sided CUSUMs run side by side (each
// two-sided test is two one-sided ones; false alarms of the one-sided tests roughly add).
double cusum_false_alarm_arl(const CusumSettings& s, int two_sided_tests) noexcept;

}  // namespace cgw::calib
