// The gateway's native messages as typed values, with their encoders and decoders. Field names
// carry unit and frame; std::nullopt is the signal's not-available value on the wire (never a
// fake number). Layout, scaling and limits come from the message catalog
// (can/message_catalog.hpp); what the encoder does with values it cannot represent is the
// signal's OutOfRange policy (docs/can-protocol.md). All functions are pure and noexcept.
//
// Enumerations and flags are plain fields: the gateway always knows them. Decoding a raw value
// that is no enumerator keeps it (static_cast), so `wire_name(x).empty()` tells it apart; a flag
// decodes as true only for raw 1.
#pragma once

#include <cstdint>
#include <optional>

#include <linux/can.h>

#include "can/id_scheme.hpp"
#include "can/protocol_enums.hpp"

namespace cgw::can {

// The rolling Counter: 0..254, then 0 again (255 is its not-available value).
constexpr std::uint8_t next_counter(std::uint8_t c) noexcept {
  return c >= 254 ? std::uint8_t{0} : static_cast<std::uint8_t>(c + 1);
}

struct CompassHeadingMsg {
  std::optional<double> heading_deg;  // body x axis, clockwise from north, [0, 360)
  std::optional<double> pitch_deg;    // nose up positive, [-90, 90]
  std::optional<double> roll_deg;     // right side down positive, [-180, 180]
  HeadingReference reference = HeadingReference::magnetic;
  bool compensated = false;  // the installation compensation is applied
  SensorState sensor_state = SensorState::no_data;
  std::uint8_t counter = 0;
  bool level_assumed = false;  // heading from the field without tilt: carrier assumed level

  friend bool operator==(const CompassHeadingMsg&, const CompassHeadingMsg&) = default;
};

// Body (carrier) frame, compensated: m_b = M(alpha, beta)^T m_s.
struct CompassFieldMsg {
  std::optional<double> x_body_uT;
  std::optional<double> y_body_uT;
  std::optional<double> z_body_uT;
  std::uint8_t counter = 0;

  friend bool operator==(const CompassFieldMsg&, const CompassFieldMsg&) = default;
};

// Sensor frame, as measured.
struct CompassFieldRawMsg {
  std::optional<double> x_sensor_uT;
  std::optional<double> y_sensor_uT;
  std::optional<double> z_sensor_uT;
  std::uint8_t counter = 0;

  friend bool operator==(const CompassFieldRawMsg&, const CompassFieldRawMsg&) = default;
};

struct GatewayCommandMsg {
  std::optional<Opcode> opcode;          // nullopt: not available (raw 255)
  std::optional<std::uint8_t> sequence;  // 0..254; nullopt: not available (raw 255)
  std::optional<std::int32_t> argument;  // meaning per opcode (docs/can-protocol.md)

  friend bool operator==(const GatewayCommandMsg&, const GatewayCommandMsg&) = default;
};

struct GatewayCommandAckMsg {
  std::optional<Opcode> opcode;  // echoed; nullopt when the command did not carry one
  std::optional<std::uint8_t> sequence;
  CommandResult result = CommandResult::ok;

  friend bool operator==(const GatewayCommandAckMsg&, const GatewayCommandAckMsg&) = default;
};

struct CalibrationStatusMsg {
  CalibrationState state = CalibrationState::idle;
  std::optional<double> progress_pct;  // [0, 100]
  std::optional<double> coverage_deg;  // heading arc covered, [0, 360]
  std::optional<std::uint32_t> samples;
  Reason reason = Reason::none;

  friend bool operator==(const CalibrationStatusMsg&, const CalibrationStatusMsg&) = default;
};

// Angles of the model m_s = Rx(beta) Ry(alpha) m_b (docs/conventions.md), in degrees.
struct CalibrationResultMsg {
  std::optional<double> alpha_deg;
  std::optional<double> beta_deg;
  std::optional<double> sigma_alpha_deg;  // 1-sigma
  std::optional<double> sigma_beta_deg;
  std::optional<Quality> quality;  // nullopt: no calibration to judge (raw 15, not available)
  bool active = false;             // this calibration is the one applied

  friend bool operator==(const CalibrationResultMsg&, const CalibrationResultMsg&) = default;
};

// The counts are per GatewayHealth period (since the previous one) and saturate at their
// maximum (254; CommandsRejected 126).
struct GatewayHealthMsg {
  std::optional<std::uint32_t> uptime_s;
  SensorState sensor_state = SensorState::no_data;
  BusState bus_state = BusState::active;
  std::optional<std::uint32_t> serial_lines_accepted;
  std::optional<std::uint32_t> serial_lines_rejected;
  std::optional<std::uint32_t> can_frames_dropped;
  std::optional<std::uint32_t> commands_rejected;
  CalibrationFileState calibration_file = CalibrationFileState::ok;

  friend bool operator==(const GatewayHealthMsg&, const GatewayHealthMsg&) = default;
};

// Cumulative since start-up, wrapping modulo 2^32 (the gateway reduces its 64-bit counts): a
// receiver takes the difference of two frames modulo 2^32. No not-available value.
struct GatewayCountersMsg {
  std::uint32_t serial_lines_accepted = 0;
  std::uint32_t serial_lines_rejected = 0;

  friend bool operator==(const GatewayCountersMsg&, const GatewayCountersMsg&) = default;
};

// Cumulative since start-up, wrapping modulo 2^16; differences of frames one second apart are
// exact (fewer than 2^16 frames a second on any CAN bus). No not-available value.
struct GatewayDropsMsg {
  std::uint16_t can_rx_dropped_kernel = 0;    // the kernel's receive queue overflowed
  std::uint16_t commands_dropped_budget = 0;  // a sender exceeded its per-source budget
  std::uint16_t can_frames_dropped = 0;       // frames we did not send
  std::uint16_t commands_rejected = 0;        // answered with a Result other than Ok

  friend bool operator==(const GatewayDropsMsg&, const GatewayDropsMsg&) = default;
};

// CompassIntegrity, one struct per page (the multiplexor Page is implied by the type). Angles in
// degrees as in CalibrationResultMsg; the deviations are measured minus the calibration's.
struct CompassIntegrityMountMsg {
  MountState state = MountState::no_reference;
  std::optional<double> alpha_deg;  // the monitor's estimate from its window
  std::optional<double> beta_deg;
  std::optional<double> sigma_alpha_deg;
  std::optional<double> sigma_beta_deg;
  std::optional<double> window_turning_deg;

  friend bool operator==(const CompassIntegrityMountMsg&,
                         const CompassIntegrityMountMsg&) = default;
};

struct CompassIntegrityTiltMsg {
  std::optional<double> alpha_deg;  // from the long-run mean device tilt
  std::optional<double> beta_deg;
  std::optional<double> sigma_alpha_deg;
  std::optional<double> sigma_beta_deg;
  bool estimates_disagree = false;

  friend bool operator==(const CompassIntegrityTiltMsg&, const CompassIntegrityTiltMsg&) = default;
};

struct CompassIntegrityDisturbanceMsg {
  bool disturbed = false;
  std::optional<double> magnitude_deviation_uT;
  std::optional<double> inclination_deviation_deg;
  std::optional<double> heading_sigma_deg;  // 1-sigma of CompassHeading.Heading
  std::optional<std::uint32_t> disturbances;

  friend bool operator==(const CompassIntegrityDisturbanceMsg&,
                         const CompassIntegrityDisturbanceMsg&) = default;
};

// Encoders: the frame to send, ID from `ids` (node ids.node_id). The 29-bit command pair is
// addressed (can/id_scheme.hpp): a command from `sender`, an ack to `to`, the sender of the
// command it answers (both ignored with 11-bit IDs).
can_frame encode(const CompassHeadingMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const CompassFieldMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const CompassFieldRawMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const GatewayCommandMsg& m, const IdScheme& ids,
                 std::uint8_t sender = kDefaultToolAddress) noexcept;
can_frame encode(const GatewayCommandAckMsg& m, const IdScheme& ids,
                 std::uint8_t to = kDefaultToolAddress) noexcept;
can_frame encode(const CalibrationStatusMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const CalibrationResultMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const GatewayHealthMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const GatewayCountersMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const GatewayDropsMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const CompassIntegrityMountMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const CompassIntegrityTiltMsg& m, const IdScheme& ids) noexcept;
can_frame encode(const CompassIntegrityDisturbanceMsg& m, const IdScheme& ids) noexcept;

// Decoders: nullopt unless `f` is message M of node ids.node_id with its exact layout (29-bit
// command pair: from or to any peer).
template <class M>
std::optional<M> decode(const can_frame& f, const IdScheme& ids) noexcept;

template <>
std::optional<CompassHeadingMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<CompassFieldMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<CompassFieldRawMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<GatewayCommandMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<GatewayCommandAckMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<CalibrationStatusMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<CalibrationResultMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<GatewayHealthMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<GatewayCountersMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<GatewayDropsMsg> decode(const can_frame&, const IdScheme&) noexcept;
// The CompassIntegrity pages: nullopt also for a frame of another page.
template <>
std::optional<CompassIntegrityMountMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<CompassIntegrityTiltMsg> decode(const can_frame&, const IdScheme&) noexcept;
template <>
std::optional<CompassIntegrityDisturbanceMsg> decode(const can_frame&, const IdScheme&) noexcept;

// The gateway's view of a received frame: is it a command for us, and is it well formed? Every
// outcome except not_a_command must be answered with a GatewayCommandAck (Malformed for the
// malformed ones, echoing whatever opcode/sequence the frame carried).
enum class CommandFrameStatus : std::uint8_t {
  ok,                      // well formed (the opcode may still be unknown: see is_known)
  not_a_command,           // another ID, another node, or an error frame: ignore
  wrong_length,            // DLC is not 8
  remote_frame,            // RTR frame on the command ID
  sequence_not_available,  // Sequence raw 255
};
struct CommandDecode {
  CommandFrameStatus status = CommandFrameStatus::not_a_command;
  GatewayCommandMsg command;  // when malformed: the fields the frame did carry, else nullopt
  // 29-bit: the sender's source address, which the ack goes back to; 11-bit: none (the ID
  // carries no sender).
  std::optional<std::uint8_t> sender;

  bool is_command() const noexcept { return status != CommandFrameStatus::not_a_command; }
  bool malformed() const noexcept { return is_command() && status != CommandFrameStatus::ok; }
};
CommandDecode decode_gateway_command(const can_frame& f, const IdScheme& ids) noexcept;

// True for the opcodes this protocol version defines.
bool is_known(Opcode op) noexcept;

}  // namespace cgw::can
