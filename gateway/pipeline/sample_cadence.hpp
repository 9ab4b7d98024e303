// When a periodic sensor took its samples, recovered from the times its lines arrived. Pure: fed
// each line's arrival time (steady clock), returns the time that sample was taken, on the same
// clock.
//
// Why: a rate (gateway/pipeline/rate_of_turn.hpp) is a slope over time, and arrival times are
// not sample times when the gateway, or the machine under it, stalls. The lines queued meanwhile
// then arrive within a millisecond of each other and a slope over them is off by any amount
// (477 deg/s at a true 10 deg/s in CI, with two test VMs and a build beside the gateway; see
// tests/pipeline/sample_cadence_test.cpp). A compass emits at a steady cadence T and its line
// arrives at the sample time plus a delay d >= 0 (UART, driver, scheduling), so sample k was taken
// no later than any earlier line's arrival plus their distance in samples:
//     s_k = min over recent j <= k of (a_j + (k - j) T)
// the lower envelope: the least-delayed recent line anchors the others. T is the larger of the
// medians of the last 5 and the last 15 arrival intervals: a stall adds one long interval and a
// few short ones, which the medians ignore; a slower device is learnt within 3 lines, a faster
// one within 8 (meanwhile the stamps are the arrivals: a period too long never binds). The
// envelope then uses a period measured over L lines (between the two farthest-apart recent lines
// it left at their arrival, else the median over spans of half the recent run) and anchors at
// most L lines back: an anchor k lines back multiplies the period's error by k.
// "Recent" is the lines that arrived within the horizon before this one (at most 64 of them) at
// the same cadence (their period within 25 % of today's: lines from before a change of the
// output rate would count the distance in the wrong unit):
// a stall up to that long is undone; longer gaps restart from the arrival time. The price is a
// lost line (a checksum error, a dropped byte): the index distance to the anchors is one short,
// so the next stamps are early by up to T, until the anchors before the loss leave the horizon.
// On a healthy stream (delays small and alike) the stamps are the arrival times, less the jitter.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <optional>

namespace cgw::gateway {

class SampleCadence {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kAnchors = 64;    // arrivals kept
  static constexpr std::size_t kIntervals = 15;  // arrival intervals in the cadence's medians

  explicit SampleCadence(Clock::duration horizon = std::chrono::seconds(1)) noexcept
      : horizon_(horizon) {}

  // The sample time of the line that arrived at `arrival`: never later than `arrival`, never
  // earlier than the previous stamp. nullopt (and not remembered) for an arrival before the
  // previous one.
  std::optional<Clock::time_point> stamp(Clock::time_point arrival) noexcept;

  // The device's sample period, the robust estimate from the arrival intervals (stamp() refines
  // it over several lines); nullopt until 3 intervals are known.
  std::optional<Clock::duration> period() const noexcept;

  // Forget the stream (the sensor reconnected or changed mode).
  void reset() noexcept { count_ = 0; }

 private:
  struct Line {
    Clock::time_point arrival;
    Clock::time_point stamp;
    Clock::duration period;  // the cadence (median) when it arrived; zero while unknown
  };
  const Line& line(std::size_t back) const noexcept {  // 0 = the newest
    return lines_[(head_ + kAnchors - back) % kAnchors];
  }
  Clock::time_point arrival_at(std::size_t back) const noexcept { return line(back).arrival; }
  Clock::duration horizon_;
  std::array<Line, kAnchors> lines_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace cgw::gateway
