// A network profile: how the gateway appears on one kind of CAN network (its own native protocol,
// NMEA 2000, J1939). A profile is a table of messages plus the network management that network
// needs (address claim, requests), and it is pure: the wiring (gateway/gateway_app.cpp) feeds it
// received frames, the pipeline's latest values and the calibration session's answers, each
// with `now`, and performs what it returns — frames to send, commands for the session, an
// address to persist. It never reads a clock or touches a socket, so tests drive it directly.
//
// What every profile guarantees: malformed or foreign frames change nothing; every command frame
// addressed to the gateway and within its sender's budget becomes exactly one session event (so
// it gets exactly one answer); a value without a fresh sample goes out as not-available, never as
// a repeat.
//
// Units: as in gateway/pipeline/carrier_outputs.hpp (degrees, microtesla, carrier frame); each
// profile converts to its network's units (NMEA 2000: radians) in its own encoders.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <linux/can.h>

#include "can/j1939/j1939_message.hpp"
#include "can/protocol_enums.hpp"
#include "can/received_frame.hpp"
#include "can/tx_queue.hpp"
#include "gateway/calibration/calibration_session_actions.hpp"
#include "gateway/calibration/calibration_session_events.hpp"
#include "gateway/pipeline/carrier_outputs.hpp"
#include "gateway/pipeline/integrity_monitor.hpp"

namespace cgw::gateway::profiles {

using Clock = std::chrono::steady_clock;

// A raw frame and its class: the transport's own type, so a sample's frames go to the socket
// as they are, in one batch.
using OutgoingFrame = can::TxFrame;

// What the gateway knows at an instant, for the periodic messages. Counters are cumulative since
// start-up (each profile reports them the way its network expects).
struct GatewaySnapshot {
  const std::optional<CarrierOutputs>* latest = nullptr;  // the pipeline's newest outputs
  can::SensorState sensor_state = can::SensorState::no_data;
  can::BusState bus_state = can::BusState::active;
  can::CalibrationFileState calibration_file = can::CalibrationFileState::missing;
  // The declination the heading output uses, when one is configured or was set by command.
  std::optional<double> declination_east_deg;
  std::chrono::seconds uptime{0};
  // The active calibration: none (uncompensated), its quality and age when committed.
  bool calibration_active = false;
  bool calibration_poor = false;
  std::optional<std::chrono::seconds> calibration_age;
  std::uint64_t serial_lines_accepted = 0;
  std::uint64_t serial_lines_rejected = 0;
  std::uint64_t can_frames_dropped = 0;
  std::uint64_t commands_rejected = 0;
  // Received frames lost before the gateway saw them: the kernel's receive queue overflowed
  // (SO_RXQ_OVFL), or the sender exceeded its command budget (gateway/profiles/command_budget.hpp).
  std::uint64_t can_rx_dropped_kernel = 0;
  std::uint64_t commands_dropped_budget = 0;
  // The integrity monitors' latest report (mount monitor, field disturbance detector).
  const IntegrityReport* integrity = nullptr;
};

// Who sent a frame that asks the gateway for an answer (a command, a request): the key of the
// per-source command budget. 0..253: the sender's source address; kUnaddressedSource for
// networks whose frames carry none (native 11-bit identifiers).
inline constexpr std::uint16_t kUnaddressedSource = 256;

// Which socket a profile speaks through: raw CAN frames (CAN_RAW), or parameter groups on the
// kernel's J1939 stack (CAN_J1939), which does the transport protocol and address tracking.
enum class TransportKind : std::uint8_t { raw, j1939 };

// What a profile asks the wiring to do, in order.
struct ProfileOutput {
  std::vector<OutgoingFrame> frames;                     // raw profiles
  std::vector<std::uint8_t> j1939_claims;                // J1939: claim this address (254: cannot)
  std::vector<can::j1939::J1939Message> j1939_messages;  // J1939: send from our address
  std::vector<SessionEvent> session_events;              // Command / MalformedCommand from the bus
  std::optional<std::uint8_t> persist_address;           // a newly claimed source address to keep
  std::vector<std::string> log_info;                     // state changes worth one log line each

  void send(const can_frame& f, can::TxClass cls) { frames.push_back({f, cls}); }
  // Empty again, keeping the capacity (the per-sample path reuses one ProfileOutput).
  void clear() noexcept {
    frames.clear();
    j1939_claims.clear();
    j1939_messages.clear();
    session_events.clear();
    persist_address.reset();
    log_info.clear();
  }
};

class NetworkProfile {
 public:
  virtual ~NetworkProfile() = default;

  virtual std::string_view name() const noexcept = 0;

  virtual TransportKind transport() const noexcept { return TransportKind::raw; }

  // J1939 profiles: the NAME the socket is bound to, and the PGNs to receive.
  virtual std::uint64_t j1939_name() const noexcept { return 0; }
  virtual std::vector<std::uint32_t> j1939_receive_pgns() const { return {}; }

  // Kernel receive filters for the frames this profile consumes (commands, requests, claims).
  virtual std::vector<can_filter> receive_filters() const = 0;

  // Once, when the CAN transport is up (address claim starts here).
  virtual void start(Clock::time_point now, ProfileOutput& out) = 0;

  virtual void on_frame(const can::ReceivedFrame& f, Clock::time_point now, ProfileOutput& out) = 0;

  // A parameter group from the kernel's J1939 stack (J1939 profiles only).
  virtual void on_j1939(const can::j1939::J1939Message&, Clock::time_point, ProfileOutput&) {}

  // The sender of a frame that on_frame/on_j1939 would answer (a command or request addressed to
  // us, malformed ones included), else nullopt (address claims, foreign frames). Cheap and
  // side-effect free: the wiring asks it before on_frame to apply the per-source command budget,
  // so that a flood costs a classification, not a decode, an answer and a log line.
  virtual std::optional<std::uint16_t> answer_source(const can::ReceivedFrame&) const noexcept {
    return std::nullopt;
  }
  virtual std::optional<std::uint16_t> answer_source(
      const can::j1939::J1939Message&) const noexcept {
    return std::nullopt;
  }

  // Every new pipeline output as it is produced (SIDs, the rate of turn), `now` = its time.
  virtual void on_sample(const CarrierOutputs& o, Clock::time_point now, ProfileOutput& out) = 0;

  // The integrity report changed state (mount verdict, disagreement, disturbance flag): the
  // profiles that publish it do so at once, not only at their next period.
  virtual void on_integrity(const IntegrityReport&, const IntegrityChanges&, Clock::time_point,
                            ProfileOutput&) {}

  // Time passes: periodic data and network-management timers. Call at next_wakeup().
  virtual void on_tick(const GatewaySnapshot& g, Clock::time_point now, ProfileOutput& out) = 0;
  virtual Clock::time_point next_wakeup() const noexcept = 0;

  // The calibration session's answers, in this network's messages. An ack goes to whoever sent
  // the command it answers (on addressed networks).
  virtual void on_ack(const SendAck& a, ProfileOutput& out) = 0;
  virtual void on_status(const PublishStatus& s, ProfileOutput& out) = 0;
  virtual void on_result(const PublishResult& r, ProfileOutput& out) = 0;

  // One line for the start-up log: addresses, IDs.
  virtual std::string describe() const = 0;
};

}  // namespace cgw::gateway::profiles
