// compass-ctl's picture of one gateway, folded from the frames it sees: the latest value of each
// native message of the node, when it came, and how often each message arrives. Pure: frames and
// `now` (seconds on any monotonic clock) in, no sockets. A verdict on the gateway's health (for
// `compass-ctl status`) is derived from it. Units as in can/messages.hpp (degrees, µT).
//
// The native protocol's frames are folded in by apply(); the NMEA 2000 and J1939 profiles fold
// theirs through their CtlProfile (ctl_profile.hpp) into the same fields, plus what only they
// send (the NMEA 2000 Heartbeat, the J1939 DM1). Rates are kept per native kind (for the lines
// of `watch`) and per message name as the profile's catalog spells it (for --json).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <linux/can.h>

#include "can/id_scheme.hpp"
#include "can/j1939/diagnostics.hpp"
#include "can/messages.hpp"
#include "can/nmea2000/standard_pgns.hpp"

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
  // CompassIntegrity, page by page (each frame carries one).
  std::optional<can::CompassIntegrityMountMsg> integrity_mount;
  std::optional<can::CompassIntegrityTiltMsg> integrity_tilt;
  std::optional<can::CompassIntegrityDisturbanceMsg> integrity_disturbance;
  std::optional<can::n2k::Heartbeat> heartbeat;      // NMEA 2000 only
  std::optional<can::j1939::DiagnosticMessage> dm1;  // J1939 only: the active DTCs
  // When a heading with a value last came (NMEA 2000 sends "unknown" while the compass is gone).
  std::optional<double> heading_value_s;
  // Whether `heading` carries the gateway's compensated/sensor flags (NMEA 2000's 127250 has
  // none: they are not shown then).
  bool heading_flags_known = true;
  std::array<MessageStats, can::kMessageKindCount> stats;
  std::map<std::string, MessageStats, std::less<>> by_name;  // catalog name -> arrivals
  std::optional<double> first_seen_s;

  // Folds one frame in; returns which message it was (nullopt: not one of this node's, or a
  // command/ack, which the command exchange handles).
  std::optional<can::MessageKind> apply(const can_frame& f, const can::IdScheme& ids, double now_s);

  // Counts one message of the gateway: `name` as its catalog names it, `kind` the native message
  // it updated (if any).
  void note(std::optional<can::MessageKind> kind, std::string_view name, double now_s);

  const MessageStats& of(can::MessageKind k) const { return stats[static_cast<std::size_t>(k)]; }
};

enum class Health : std::uint8_t { healthy, not_seen, fault };
struct HealthVerdict {
  Health health = Health::not_seen;
  std::vector<std::string> faults;  // in words, empty unless fault
  std::vector<std::string> notes;   // shown, but no fault (e.g. J1939's "no calibration" DTC)
};
// not_seen until a GatewayHealth arrived. A fault: the sensor not Ok (FieldDisturbed is a
// note: the heading is degraded, the gateway is not at fault), the bus passive, off or down, or a
// calibration file that is corrupt or of another sensor. (The profiles' own rules are
// CtlProfile::judge.)
HealthVerdict judge(const GatewayView& v);

// The native profile's notes from the CompassIntegrity pages: a suspected mount shift, mount
// estimates that disagree, a disturbed field (not again when GatewayHealth already said
// FieldDisturbed). Never a fault. (J1939 says the same with its DTCs, notes by dtc_is_fault.)
void note_integrity(const GatewayView& v, HealthVerdict& verdict);

// The gateway sends every CompassIntegrity page once a second: `status` waits for all three,
// or this long after the gateway was first seen (a gateway too old to send them).
inline constexpr double kIntegrityWaitS = 1.5;
bool integrity_settled(const GatewayView& v, double now_s);

}  // namespace cgw::ctl
