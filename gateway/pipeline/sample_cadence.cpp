#include "gateway/pipeline/sample_cadence.hpp"

#include <algorithm>

namespace cgw::gateway {

namespace {

template <std::size_t N>
SampleCadence::Clock::duration median(std::array<SampleCadence::Clock::duration, N> d,
                                      std::size_t n) noexcept {
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(d.begin(), mid, d.begin() + static_cast<std::ptrdiff_t>(n));
  return *mid;
}

}  // namespace

std::optional<SampleCadence::Clock::duration> SampleCadence::period() const noexcept {
  const std::size_t n = std::min(count_ > 0 ? count_ - 1 : 0, kIntervals);
  if (n < 3) return std::nullopt;
  std::array<Clock::duration, kIntervals> d{};
  for (std::size_t i = 0; i < n; ++i)
    d[i] = arrival_at(i) - arrival_at(i + 1);
  // The larger of the medians over the last 5 and the last 15 intervals. A period too short
  // squeezes the stamps together and inflates a rate; one too long only leaves the arrival
  // times in place (the envelope's own term). The short median learns a slower device within 3
  // lines; the long one is not fooled by a stall's burst of up to 7 queued lines.
  const Clock::duration t = std::max(median(d, std::min<std::size_t>(n, 5)), median(d, n));
  if (t <= Clock::duration::zero()) return std::nullopt;  // mostly bursts: no cadence to trust
  return t;
}

std::optional<SampleCadence::Clock::time_point> SampleCadence::stamp(
    Clock::time_point arrival) noexcept {
  if (count_ > 0 && arrival < arrival_at(0)) return std::nullopt;
  Clock::time_point s = arrival;
  const auto coarse = period();
  if (coarse) {
    const Clock::duration tolerance = *coarse / 4;
    const auto same_cadence = [&](const Line& l) {
      const Clock::duration off = l.period - *coarse;
      return off <= tolerance && -off <= tolerance;
    };
    // An anchor k lines back multiplies the period's error by k, and an interval carries the
    // jitter of two arrivals: a period measured over L lines is L times better, and anchors are
    // used only as far back as the period was measured, so the error stays within the jitter.
    // Measured over L lines: between the two farthest-apart recent lines at today's cadence that
    // the envelope left at their arrival (the least delayed ones: exact through a stall); else
    // the median over spans of half the recent run (good under jitter) when it agrees with the
    // median of intervals; else that median (L = 3).
    Clock::duration t = *coarse;
    std::size_t reach = 3;
    std::size_t run = 0;
    std::optional<std::size_t> newest_kept, oldest_kept;
    for (; run < count_; ++run) {
      const Line& l = line(run);
      if (arrival - l.arrival >= horizon_ || !same_cadence(l)) break;
      if (l.stamp != l.arrival) continue;
      if (!newest_kept) newest_kept = run;
      oldest_kept = run;
    }
    const auto agrees = [&](Clock::duration fine) {
      const Clock::duration off = fine - *coarse;
      return off <= *coarse / 10 && -off <= *coarse / 10;
    };
    const std::size_t span = run / 2;
    if (newest_kept && *oldest_kept - *newest_kept >= 4) {
      const std::size_t k = *oldest_kept - *newest_kept;
      const Clock::duration fine = (line(*newest_kept).arrival - line(*oldest_kept).arrival) /
                                   static_cast<Clock::rep>(k);
      if (agrees(fine)) {
        t = fine;
        reach = std::max(reach, k + 1);
      }
    } else if (span >= 3 && run - span >= 3) {
      std::array<Clock::duration, kAnchors> d{};
      const std::size_t n = run - span;
      for (std::size_t i = 0; i < n; ++i)
        d[i] = (line(i).arrival - line(i + span).arrival) / static_cast<Clock::rep>(span);
      const Clock::duration fine = median(d, n);
      if (agrees(fine)) {
        t = fine;
        reach = std::max(reach, span);
      }
    }
    for (std::size_t back = 0; back < run && back < reach; ++back)
      s = std::min(s, line(back).arrival + static_cast<Clock::rep>(back + 1) * t);
  }
  // The period moves a little from line to line, and with it the envelope: never backwards.
  if (count_ > 0) s = std::max(s, line(0).stamp);
  head_ = (head_ + 1) % kAnchors;
  lines_[head_] = {arrival, s, coarse.value_or(Clock::duration::zero())};
  if (count_ < kAnchors) ++count_;
  return s;
}

}  // namespace cgw::gateway
