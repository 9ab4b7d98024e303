// Small pieces every network profile needs: a TX period from a rate, whether the compass is live
// (its values may be sent), and the native GatewayHealth with its per-period counts, which the
// native and the J1939 profile both send.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "can/messages.hpp"
#include "gateway/profiles/network_profile.hpp"

namespace cgw::gateway::profiles {

// 0 Hz (or less, or NaN): zero, which the schedules treat as "never".
inline Clock::duration period_of(double hz) noexcept {
  if (!(hz > 0.0)) return Clock::duration::zero();
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
}

// A stale or disconnected compass must not look live, whatever was cached.
constexpr bool sensor_live(can::SensorState s) noexcept {
  return s == can::SensorState::ok || s == can::SensorState::device_alarm ||
         s == can::SensorState::field_disturbed;
}

// GatewayHealth carries counts per period: it keeps the cumulative values of the previous one.
// The counts saturate at 254 (the codec saturates each signal at its own maximum too).
class HealthCounts {
 public:
  can::GatewayHealthMsg next(const GatewaySnapshot& g) noexcept {
    can::GatewayHealthMsg m;
    m.uptime_s = static_cast<std::uint32_t>(g.uptime.count());
    m.sensor_state = g.sensor_state;
    // As in CompassHeading: a live compass whose latest field is disturbed.
    if (m.sensor_state == can::SensorState::ok && g.latest && *g.latest &&
        (*g.latest)->field_disturbed) {
      m.sensor_state = can::SensorState::field_disturbed;
    }
    m.bus_state = g.bus_state;
    m.serial_lines_accepted = delta(g.serial_lines_accepted, lines_accepted_);
    m.serial_lines_rejected = delta(g.serial_lines_rejected, lines_rejected_);
    m.can_frames_dropped = delta(g.can_frames_dropped, frames_dropped_);
    m.commands_rejected = delta(g.commands_rejected, commands_rejected_);
    m.calibration_file = g.calibration_file;
    lines_accepted_ = g.serial_lines_accepted;
    lines_rejected_ = g.serial_lines_rejected;
    frames_dropped_ = g.can_frames_dropped;
    commands_rejected_ = g.commands_rejected;
    return m;
  }

 private:
  static std::uint32_t delta(std::uint64_t now, std::uint64_t before) noexcept {
    const std::uint64_t d = now >= before ? now - before : 0;
    return static_cast<std::uint32_t>(std::min<std::uint64_t>(d, 254));
  }
  std::uint64_t lines_accepted_ = 0, lines_rejected_ = 0, frames_dropped_ = 0,
                commands_rejected_ = 0;
};

}  // namespace cgw::gateway::profiles
