// Rate of turn from the heading stream, for NMEA 2000 PGN 127251 (and any profile that wants
// it). Pure: fed with (heading, arrival time of its line), asked for the rate at a time.
//
// How: headings are unwrapped across 0/360 (each step taken as the shortest turn, so up to
// ±180° between two samples) and the rate is the least-squares slope of unwrapped heading over
// time within a sliding window (default 0.5 s). For a steady turn that slope is exact; the lag
// is half the window (0.25 s by default) for a turn whose rate changes, and the noise of the
// estimate falls with the number of samples in the window (for N evenly spaced samples over
// the window W with heading noise σ: σ_rate ≈ σ·√(12/N)/W). Unknown (nullopt) while fewer than
// two samples lie in the window, i.e. after a gap or at start. Degrees per second, clockwise
// (heading increasing) positive, as NMEA 2000 expects (positive = turning to starboard).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <optional>

#include "gateway/pipeline/sample_cadence.hpp"

namespace cgw::gateway {

class RateOfTurn {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kCapacity = 256;  // samples kept: 0.5 s at up to 500 Hz

  explicit RateOfTurn(Clock::duration window = std::chrono::milliseconds(500)) noexcept
      : window_(window), cadence_(2 * window) {}

  // A heading of the carrier whose line arrived at `arrival` (any reference, but always the same
  // one).
  void add(double heading_deg, Clock::time_point arrival) noexcept;

  // Forget everything (the heading reference changed, the sensor was lost).
  void reset() noexcept {
    count_ = 0;
    cadence_.reset();
  }

  // The rate over the samples within the window ending at `now`.
  std::optional<double> rate_deg_s(Clock::time_point now) const noexcept;

  Clock::duration window() const noexcept { return window_; }

 private:
  struct Point {
    Clock::time_point t;  // the sample time, as the cadence recovered it
    double unwrapped_deg;
  };
  Clock::duration window_;
  SampleCadence cadence_;
  std::array<Point, kCapacity> ring_{};
  std::size_t head_ = 0;  // index of the newest
  std::size_t count_ = 0;
};

}  // namespace cgw::gateway
