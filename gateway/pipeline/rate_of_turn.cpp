#include "gateway/pipeline/rate_of_turn.hpp"

#include <cmath>

namespace cgw::gateway {

void RateOfTurn::add(double heading_deg, Clock::time_point arrival) noexcept {
  if (!std::isfinite(heading_deg)) return;
  const auto stamped = cadence_.stamp(arrival);
  if (!stamped) return;  // out of order
  const Clock::time_point t = *stamped;
  double unwrapped = heading_deg;
  if (count_ > 0) {
    const Point& last = ring_[head_];
    if (t <= last.t) return;  // out of order or duplicate: the slope needs increasing times
    double step = std::remainder(heading_deg - last.unwrapped_deg, 360.0);
    unwrapped = last.unwrapped_deg + step;
    // Keep the numbers small: the slope only needs differences.
    if (std::fabs(unwrapped) > 1e6) {
      const double shift = std::floor(unwrapped / 360.0) * 360.0;
      for (Point& p : ring_)
        p.unwrapped_deg -= shift;
      unwrapped -= shift;
    }
  }
  head_ = (head_ + 1) % kCapacity;
  ring_[head_] = {t, unwrapped};
  if (count_ < kCapacity) ++count_;
}

std::optional<double> RateOfTurn::rate_deg_s(Clock::time_point now) const noexcept {
  // Least squares over the points with now - window < t <= now, times relative to the newest.
  if (count_ < 2) return std::nullopt;
  const Clock::time_point t0 = ring_[head_].t;
  if (t0 > now || now - t0 >= window_) return std::nullopt;
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  const double y0 = ring_[head_].unwrapped_deg;
  for (std::size_t i = 0; i < count_; ++i) {
    const Point& p = ring_[(head_ + kCapacity - i) % kCapacity];
    if (now - p.t >= window_) break;
    const double t = std::chrono::duration<double>(p.t - t0).count();
    const double y = p.unwrapped_deg - y0;
    n += 1;
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  if (n < 2) return std::nullopt;
  const double denom = n * stt - st * st;
  if (!(denom > 0)) return std::nullopt;
  return (n * sty - st * sy) / denom;
}

}  // namespace cgw::gateway
