// compass-ctl's picture of one gateway, folded from the frames it sees: the latest value of each
// native message of the node, when it came, and how often each message arrives. Pure: frames and
// `now` (seconds on any monotonic clock) in, no sockets. A verdict on the gateway's health (for
// `compass-ctl status`) is derived from it. Units as in can/messages.hpp (degrees, µT).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <linux/can.h>

#include "can/id_scheme.hpp"
#include "can/messages.hpp"

namespace cgw::ctl {

// Arrival times of one message kind over the last kRateWindowS seconds.
inline constexpr double kRateWindowS = 5.0;
struct MessageStats {
  std::uint64_t count = 0;
  std::optional<double> last_s;
  std::deque<double> recent_s;

  // Frames per second over the window (0 before two frames).
  double rate_hz(double now_s) const;
};

struct GatewayView {
  std::optional<can::CompassHeadingMsg> heading;
  std::optional<can::CompassFieldMsg> field;
  std::optional<can::CompassFieldRawMsg> field_raw;
  std::optional<can::CalibrationStatusMsg> status;
  std::optional<can::CalibrationResultMsg> result;
  std::optional<can::GatewayHealthMsg> health;
  std::optional<can::GatewayCountersMsg> counters;
  std::optional<can::GatewayDropsMsg> drops;
  std::array<MessageStats, can::kMessageKindCount> stats;
  std::optional<double> first_seen_s;

  // Folds one frame in; returns which message it was (nullopt: not one of this node's, or a
  // command/ack, which the command exchange handles).
  std::optional<can::MessageKind> apply(const can_frame& f, const can::IdScheme& ids, double now_s);

  const MessageStats& of(can::MessageKind k) const { return stats[static_cast<std::size_t>(k)]; }
};

enum class Health : std::uint8_t { healthy, not_seen, fault };
struct HealthVerdict {
  Health health = Health::not_seen;
  std::vector<std::string> faults;  // in words, empty unless fault
};
// not_seen until a GatewayHealth arrived. A fault: the sensor not Ok, the bus passive, off or
// down, or a calibration file that is corrupt or of another sensor.
HealthVerdict judge(const GatewayView& v);

}  // namespace cgw::ctl
