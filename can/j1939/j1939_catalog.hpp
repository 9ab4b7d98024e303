// The J1939 profile's message catalog: the ONE description of every single-frame PGN the gateway
// sends or reads on a J1939 network, signal by signal (can/signal_spec.hpp), with the SPN of
// every standard parameter. The typed codecs (standard_pgns.hpp, native_payloads.hpp), the J1939
// DBC (j1939_dbc.hpp, shipped as dbc/compass_gateway_j1939.dbc) and compass-decode --profile
// j1939 are generated from it. DM1/DM2 (diagnostics.hpp) are variable-length and not in it.
//
// Standard PGNs (SAE J1939-71): 65256 Vehicle Direction/Speed and 61459 Slope Sensor
// Information. Units: deg (bearing clockwise from north, pitch nose up and roll right side down
// positive), deg/s, km/h, m, ms. J1939 rule for numbers of 1, 2 and 4 bytes: the top of the raw
// range is not data -- 2 bytes: 0xFB00..0xFDFF reserved, 0xFE00..0xFEFF error, 0xFF00..0xFFFF
// not available (1 byte: 0xFB..0xFD, 0xFE, 0xFF); the gateway sends all ones (0xFFFF, 0xFF) for
// not available, and every value of those ranges decodes as no value (std::nullopt). 2-bit
// states: 2 error, 3 not available. Reserved bits are 1s.
//
// The gateway's own data are the native messages (can/message_catalog.hpp: same signals, layout,
// units, enum tables; the native arrays are reused, not copied), 8 bytes with no header (J1939's
// proprietary PGNs have none): broadcast on Proprietary B 0xFF40 + native slot, and the addressed
// pair GatewayCommand (tool -> gateway) / GatewayCommandAck (gateway -> the tool that sent the
// command) on Proprietary A 61184 (0xEF00, PDU1): a Proprietary B PGN cannot be addressed.
// Native signals keep the native not-available rule (all ones, or the largest positive value).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "can/j1939/j1939_enums.hpp"
#include "can/j1939/j1939_id.hpp"
#include "can/message_catalog.hpp"
#include "can/signal_spec.hpp"

namespace cgw::can::j1939 {

// The single-frame PGNs of the profile, in catalog order.
enum class J1939MessageKind : std::uint8_t {
  vehicle_direction_speed,
  slope_sensor_information,
  compass_heading,
  compass_field,
  compass_field_raw,
  calibration_status,
  calibration_result,
  gateway_health,
  gateway_counters,
  gateway_drops,
  gateway_command,
  gateway_command_ack,
  compass_integrity,
};
inline constexpr std::size_t kJ1939MessageKindCount = 13;

// Who a message goes to: everyone (PDU2), the gateway (PDU1, from the service tool) or the
// service tool (PDU1, the gateway's answer to the sender of a command).
enum class J1939Direction : std::uint8_t { broadcast, to_gateway, to_tool };

struct J1939MessageSpec {
  J1939MessageKind kind{};
  std::string_view name{};
  std::uint32_t pgn = 0;
  std::uint8_t priority = 6;        // default priority
  std::uint32_t cycle_time_ms = 0;  // 0 = on events
  std::uint32_t fast_cycle_time_ms = 0;
  J1939Direction direction = J1939Direction::broadcast;
  std::string_view comment{};
  std::span<const SignalSpec> signals{};
  std::span<const std::uint32_t> spns{};  // parallel to signals; 0 = no SPN (native signals)
  std::optional<MessageKind> native{};    // the native message whose payload this is
};

constexpr Sender sender_of(J1939Direction d) noexcept {
  return d == J1939Direction::to_gateway ? Sender::service_tool : Sender::gateway;
}

inline constexpr std::uint8_t kJ1939Dlc = 8;

namespace j1939_catalog_detail {

// A 2-byte J1939 parameter: valid raw 0..0xFAFF, 0xFFFF sent for not available.
constexpr SignalSpec word_parameter(std::string_view name, std::uint8_t start, double scale,
                                    double offset, double minimum, double maximum,
                                    std::string_view unit, std::string_view comment) {
  return {.name = name,
          .start_bit = start,
          .length = 16,
          .scale = scale,
          .offset = offset,
          .minimum = minimum,
          .maximum = maximum,
          .unit = unit,
          .not_available_raw = 0xFFFF,
          .comment = comment};
}

inline constexpr std::array kVehicleDirectionSpeedSignals{
    word_parameter("CompassBearing", 0, 1.0 / 128, 0.0, 0.0, 501.99, "deg",
                   "SPN 165 Compass Bearing: heading of the vehicle (body x axis), clockwise "
                   "from north, after the installation compensation; sent reduced to 0..360. "
                   "Raw 0xFB00-0xFDFF reserved, 0xFE00-0xFEFF error, 0xFF00-0xFFFF not "
                   "available."),
    word_parameter("NavigationBasedVehicleSpeed", 16, 1.0 / 256, 0.0, 0.0, 250.996, "km/h",
                   "SPN 517 Navigation-Based Vehicle Speed: always not available from the "
                   "gateway (a compass has no speed). Raw 0xFB00-0xFDFF reserved, 0xFE00-0xFEFF "
                   "error, 0xFF00-0xFFFF not available."),
    word_parameter("Pitch", 32, 1.0 / 128, -200.0, -200.0, 301.99, "deg",
                   "SPN 583 Pitch: pitch of the vehicle, nose up positive. Raw 0xFB00-0xFDFF "
                   "reserved, 0xFE00-0xFEFF error, 0xFF00-0xFFFF not available."),
    word_parameter("Altitude", 48, 0.125, -2500.0, -2500.0, 5531.875, "m",
                   "SPN 580 Altitude: always not available from the gateway. Raw 0xFB00-0xFDFF "
                   "reserved, 0xFE00-0xFEFF error, 0xFF00-0xFFFF not available."),
};
inline constexpr std::array<std::uint32_t, 4> kVehicleDirectionSpeedSpns{165, 517, 583, 580};

inline constexpr std::array kSlopeSensorInformationSignals{
    word_parameter("PitchAngle", 0, 0.002, -64.0, -64.0, 64.51, "deg",
                   "SPN 3318 Pitch Angle: pitch of the vehicle, nose up positive. Raw "
                   "0xFB00-0xFDFF reserved, 0xFE00-0xFEFF error, 0xFF00-0xFFFF not available."),
    word_parameter("RollAngle", 16, 0.002, -64.0, -64.0, 64.51, "deg",
                   "SPN 3319 Roll Angle: roll of the vehicle, right side down positive. Raw "
                   "0xFB00-0xFDFF reserved, 0xFE00-0xFEFF error, 0xFF00-0xFFFF not available."),
    word_parameter("PitchRate", 32, 0.002, -64.0, -64.0, 64.51, "deg/s",
                   "SPN 3322 Pitch Rate: rate of change of PitchAngle. Raw 0xFB00-0xFDFF "
                   "reserved, 0xFE00-0xFEFF error, 0xFF00-0xFFFF not available."),
    catalog_detail::enum_signal("PitchAngleFigureOfMerit", 48, 2, &figure_of_merit_name,
                                "SPN 3323 Pitch Angle Figure of Merit: FullyFunctional, Degraded "
                                "or Error."),
    catalog_detail::enum_signal("RollAngleFigureOfMerit", 50, 2, &figure_of_merit_name,
                                "SPN 3324 Roll Angle Figure of Merit: FullyFunctional, Degraded "
                                "or Error."),
    catalog_detail::enum_signal("PitchRateFigureOfMerit", 52, 2, &figure_of_merit_name,
                                "SPN 3325 Pitch Rate Figure of Merit: FullyFunctional, Degraded "
                                "or Error."),
    catalog_detail::enum_signal("PitchAndRollCompensated", 54, 2, &j1939_state_name,
                                "SPN 3326 Pitch and Roll Compensated: Yes when PitchAngle and "
                                "RollAngle are corrected for the sensor's installation "
                                "(misalignment) by a committed calibration."),
    SignalSpec{.name = "RollAndPitchMeasurementLatency",
               .start_bit = 56,
               .length = 8,
               .scale = 0.5,
               .minimum = 0.0,
               .maximum = 125.0,
               .unit = "ms",
               .not_available_raw = 0xFF,
               .comment = "SPN 3327 Roll and Pitch Measurement Latency: age of the angles when "
                          "the frame is sent. Raw 0xFB-0xFD reserved, 0xFE error, 0xFF not "
                          "available."},
};
inline constexpr std::array<std::uint32_t, 8> kSlopeSensorInformationSpns{3318, 3319, 3322, 3323,
                                                                          3324, 3325, 3326, 3327};

// The native messages have no SPNs.
template <MessageKind K>
inline constexpr std::array<std::uint32_t, message_spec(K).signals.size()> kNoSpns{};

}  // namespace j1939_catalog_detail

// The catalog, indexed by J1939MessageKind. Priorities: J1939-71's defaults for 65256 (6) and
// 61459 (3); the native messages 6 (J1939's default for non-control data), CompassHeading 3 (the
// 10 Hz heading, as 61459).
inline constexpr std::array<J1939MessageSpec, kJ1939MessageKindCount> kJ1939Catalog{{
    {.kind = J1939MessageKind::vehicle_direction_speed,
     .name = "VehicleDirectionSpeed",
     .pgn = kPgnVehicleDirectionSpeed,
     .priority = 6,
     .cycle_time_ms = 100,
     .comment = "SAE J1939-71 PGN 65256 (0xFEE8) Vehicle Direction/Speed: the compensated compass "
                "bearing and pitch, one per compass sample (nominally 10 Hz); speed and altitude "
                "are not available.",
     .signals = j1939_catalog_detail::kVehicleDirectionSpeedSignals,
     .spns = j1939_catalog_detail::kVehicleDirectionSpeedSpns},
    {.kind = J1939MessageKind::slope_sensor_information,
     .name = "SlopeSensorInformation",
     .pgn = kPgnSlopeSensorInformation,
     .priority = 3,
     .cycle_time_ms = 100,
     .comment = "SAE J1939-71 PGN 61459 (0xF013) Slope Sensor Information: pitch and roll of the "
                "vehicle with their figures of merit, one per compass sample.",
     .signals = j1939_catalog_detail::kSlopeSensorInformationSignals,
     .spns = j1939_catalog_detail::kSlopeSensorInformationSpns},
    {.kind = J1939MessageKind::compass_heading,
     .name = "CompassHeading",
     .pgn = kPgnCompassHeading,
     .priority = 3,
     .cycle_time_ms = 100,
     .comment = "Proprietary B PGN 65344 (0xFF40): the native CompassHeading (heading, attitude, "
                "reference, flags, counter), one per compass sample.",
     .signals = message_spec(MessageKind::compass_heading).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::compass_heading>,
     .native = MessageKind::compass_heading},
    {.kind = J1939MessageKind::compass_field,
     .name = "CompassField",
     .pgn = kPgnCompassField,
     .priority = 6,
     .cycle_time_ms = 100,
     .comment = "Proprietary B PGN 65345 (0xFF41): the native CompassField, magnetic field in "
                "the body frame, compensated, one per compass sample.",
     .signals = message_spec(MessageKind::compass_field).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::compass_field>,
     .native = MessageKind::compass_field},
    {.kind = J1939MessageKind::compass_field_raw,
     .name = "CompassFieldRaw",
     .pgn = kPgnCompassFieldRaw,
     .priority = 6,
     .cycle_time_ms = 100,
     .comment = "Proprietary B PGN 65346 (0xFF42): the native CompassFieldRaw, magnetic field in "
                "the sensor frame, uncompensated, one per compass sample (can be disabled).",
     .signals = message_spec(MessageKind::compass_field_raw).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::compass_field_raw>,
     .native = MessageKind::compass_field_raw},
    {.kind = J1939MessageKind::calibration_status,
     .name = "CalibrationStatus",
     .pgn = kPgnCalibrationStatus,
     .priority = 6,
     .cycle_time_ms = message_spec(MessageKind::calibration_status).cycle_time_ms,
     .fast_cycle_time_ms = message_spec(MessageKind::calibration_status).fast_cycle_time_ms,
     .comment = "Proprietary B PGN 65349 (0xFF45): the native CalibrationStatus, every 500 ms "
                "(GenMsgCycleTimeFast) while a calibration collects or computes, else every "
                "5000 ms, and on every state change.",
     .signals = message_spec(MessageKind::calibration_status).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::calibration_status>,
     .native = MessageKind::calibration_status},
    {.kind = J1939MessageKind::calibration_result,
     .name = "CalibrationResult",
     .pgn = kPgnCalibrationResult,
     .priority = 6,
     .comment = "Proprietary B PGN 65350 (0xFF46): the native CalibrationResult, when a result is "
                "ready, after a commit or revert, and on RequestStatus.",
     .signals = message_spec(MessageKind::calibration_result).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::calibration_result>,
     .native = MessageKind::calibration_result},
    {.kind = J1939MessageKind::gateway_health,
     .name = "GatewayHealth",
     .pgn = kPgnGatewayHealth,
     .priority = 6,
     .cycle_time_ms = message_spec(MessageKind::gateway_health).cycle_time_ms,
     .comment = "Proprietary B PGN 65351 (0xFF47): the native GatewayHealth, once a second.",
     .signals = message_spec(MessageKind::gateway_health).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::gateway_health>,
     .native = MessageKind::gateway_health},
    {.kind = J1939MessageKind::gateway_counters,
     .name = "GatewayCounters",
     .pgn = kPgnGatewayCounters,
     .priority = 6,
     .cycle_time_ms = message_spec(MessageKind::gateway_counters).cycle_time_ms,
     .comment = "Proprietary B PGN 65352 (0xFF48): the native GatewayCounters, cumulative serial "
                "line counts wrapping modulo 2^32, once a second.",
     .signals = message_spec(MessageKind::gateway_counters).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::gateway_counters>,
     .native = MessageKind::gateway_counters},
    {.kind = J1939MessageKind::gateway_drops,
     .name = "GatewayDrops",
     .pgn = kPgnGatewayDrops,
     .priority = 6,
     .cycle_time_ms = message_spec(MessageKind::gateway_drops).cycle_time_ms,
     .comment = "Proprietary B PGN 65353 (0xFF49): the native GatewayDrops, cumulative counts of "
                "lost or refused frames wrapping modulo 2^16, once a second.",
     .signals = message_spec(MessageKind::gateway_drops).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::gateway_drops>,
     .native = MessageKind::gateway_drops},
    {.kind = J1939MessageKind::gateway_command,
     .name = "GatewayCommand",
     .pgn = kPgnProprietaryA,
     .priority = 6,
     .direction = J1939Direction::to_gateway,
     .comment = "Proprietary A PGN 61184 (0xEF00) addressed to the gateway: the native "
                "GatewayCommand. Every one is answered by one GatewayCommandAck to its sender.",
     .signals = message_spec(MessageKind::gateway_command).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::gateway_command>,
     .native = MessageKind::gateway_command},
    {.kind = J1939MessageKind::gateway_command_ack,
     .name = "GatewayCommandAck",
     .pgn = kPgnProprietaryA,
     .priority = 6,
     .direction = J1939Direction::to_tool,
     .comment = "Proprietary A PGN 61184 (0xEF00) addressed to the sender of a GatewayCommand: "
                "the native GatewayCommandAck.",
     .signals = message_spec(MessageKind::gateway_command_ack).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::gateway_command_ack>,
     .native = MessageKind::gateway_command_ack},
    {.kind = J1939MessageKind::compass_integrity,
     .name = "CompassIntegrity",
     .pgn = kPgnCompassIntegrity,
     .priority = 6,
     .cycle_time_ms = message_spec(MessageKind::compass_integrity).cycle_time_ms,
     .fast_cycle_time_ms = message_spec(MessageKind::compass_integrity).fast_cycle_time_ms,
     .comment = "Proprietary B PGN 65354 (0xFF4A): the native CompassIntegrity (mount monitor, "
                "tilt estimate, field disturbance; one page per frame, multiplexor Page). Its "
                "conditions are also DTCs in DM1.",
     .signals = message_spec(MessageKind::compass_integrity).signals,
     .spns = j1939_catalog_detail::kNoSpns<MessageKind::compass_integrity>,
     .native = MessageKind::compass_integrity},
}};

constexpr const J1939MessageSpec& j1939_message_spec(J1939MessageKind kind) noexcept {
  return kJ1939Catalog[static_cast<std::size_t>(kind)];
}

// The SPN of signal `index` of `m`, 0 when it has none.
constexpr std::uint32_t spn_of(const J1939MessageSpec& m, std::size_t index) noexcept {
  return index < m.spns.size() ? m.spns[index] : 0u;
}

// The position of signal `name` in message `kind`, at compile time only (see signal_index).
consteval std::size_t j1939_signal_index(J1939MessageKind kind, std::string_view name) {
  const auto signals = j1939_message_spec(kind).signals;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].name == name) return i;
  }
  throw "no such signal in the J1939 catalog";
}

}  // namespace cgw::can::j1939
