// The NMEA 2000 profile's message catalog: the ONE description of every single-frame PGN the
// gateway sends or reads on an NMEA 2000 bus, signal by signal (can/signal_spec.hpp). The typed
// codecs (standard_pgns.hpp, proprietary.hpp), the NMEA 2000 DBC (n2k_dbc.hpp, shipped as
// dbc/compass_gateway_nmea2000.dbc) and compass-decode --profile nmea2000 are generated from it.
//
// Standard PGNs follow canboat's PGN database (the @canboat/ts-pgns 1.11 JSON that canboatjs 3.20
// uses): layouts, resolutions, ranges (RangeMin/RangeMax), lookups and default priorities.
// Units are canboat's SI units: angles in rad (heading clockwise from north, pitch bow up and roll
// starboard down positive), angular rate in rad/s, durations in s, dates in days since
// 1970-01-01. NMEA 2000 rule for numbers: the largest positive raw value is "not available"
// (std::nullopt), the one below it "error" (decoded as not a value, never sent by the gateway);
// for signed fields these are 0x7FFF.. / 0x7FFE.., not the all-ones pattern. Reserved bits are 1s.
//
// The gateway's own data travel as manufacturer-proprietary single-frame PGNs (61184 addressed,
// 65280..65535 broadcast): each starts with the 16-bit proprietary header -- bits 0..10
// ManufacturerCode, 11..12 reserved (1s), 13..15 IndustryCode (4 = Marine) -- followed by the
// native protocol's signals (can/message_catalog.hpp: same meanings, units and enum tables; deg
// and uT as there), repacked into the remaining 48 bits.
//
// The manufacturer code is configuration; kDefaultManufacturerCode = 2046 is an unregistered
// placeholder that no NMEA member company holds. A commercial product must buy its own code from
// the NMEA and configure it, or its proprietary PGNs may collide with another maker's.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "can/message_catalog.hpp"
#include "can/nmea2000/n2k_enums.hpp"
#include "can/nmea2000/n2k_id.hpp"
#include "can/signal_spec.hpp"

namespace cgw::can::n2k {

inline constexpr std::uint16_t kDefaultManufacturerCode = 2046;
inline constexpr std::uint16_t kMaxManufacturerCode = 2046;  // 2047: not available
inline constexpr std::uint8_t kDefaultGatewayAddress = 35;   // 0x23
// The DBC's service tool, 249 (0xF9): the native protocol's (can/id_scheme.hpp), one constant so
// that code using both namespaces sees one name.
using can::kDefaultToolAddress;

// The single-frame PGNs of the profile, in catalog order.
enum class N2kMessageKind : std::uint8_t {
  vessel_heading,
  rate_of_turn,
  attitude,
  magnetic_variation,
  calibration_command,
  calibration_command_ack,
  calibration_status,
  calibration_result,
  calibration_result_sigma,
  compass_field,
  compass_field_raw,
  heartbeat,
  iso_acknowledgement,
  iso_request,
};
inline constexpr std::size_t kN2kMessageKindCount = 14;

// Who a message goes to: everyone (PDU2, or PDU1 to global), the gateway (from the service tool)
// or the service tool (the gateway's answer to it).
enum class N2kDirection : std::uint8_t { broadcast, to_gateway, to_tool };

struct N2kMessageSpec {
  N2kMessageKind kind{};
  std::string_view name{};
  std::uint32_t pgn = 0;
  std::uint8_t priority = 6;  // default priority
  Sender sender = Sender::gateway;
  N2kDirection direction = N2kDirection::broadcast;
  bool proprietary = false;  // starts with the proprietary header (ManufacturerCode, IndustryCode)
  bool in_dbc = true;        // described in the NMEA 2000 DBC
  std::uint8_t dlc = 8;
  std::uint32_t cycle_time_ms = 0;  // 0 = on events
  std::uint32_t fast_cycle_time_ms = 0;
  std::string_view comment{};
  std::span<const SignalSpec> signals{};
};

namespace n2k_catalog_detail {

constexpr SignalSpec sid_signal() {
  return {.name = "SID",
          .start_bit = 0,
          .length = 8,
          .minimum = 0.0,
          .maximum = 252.0,
          .not_available_raw = 255,
          .out_of_range = OutOfRange::wrap,
          .comment =
              "Sequence identifier, 0..252 then 0 again: the same value in the PGNs "
              "computed from one compass sample (127250, 127251, 127257). 253 reserved, "
              "254 error."};
}

// ANGLE_FIX16: int16, 0.0001 rad, canboat range -3.1415926..3.1415926 rad; 0x7FFE error.
constexpr SignalSpec signed_angle(std::string_view name, std::uint8_t start, OutOfRange rule,
                                  std::string_view comment) {
  return {.name = name,
          .start_bit = start,
          .length = 16,
          .is_signed = true,
          .scale = 0.0001,
          .minimum = -3.1415,
          .maximum = 3.1415,
          .unit = "rad",
          .not_available_raw = 0x7FFF,
          .out_of_range = rule,
          .comment = comment};
}

constexpr SignalSpec lookup_signal(std::string_view name, std::uint8_t start, std::uint8_t length,
                                   ValueNameFn names, std::string_view comment) {
  return catalog_detail::enum_signal(name, start, length, names, comment);
}

// A native catalog signal (meaning, scale, limits, enum table, comment) at another position.
consteval SignalSpec native_signal(MessageKind kind, std::string_view name, std::uint8_t start) {
  SignalSpec s = message_spec(kind).signals[signal_index(kind, name)];
  s.start_bit = start;
  return s;
}
consteval SignalSpec native_signal(MessageKind kind, std::string_view name, std::uint8_t start,
                                   std::string_view comment) {
  SignalSpec s = native_signal(kind, name, start);
  s.comment = comment;
  return s;
}

constexpr SignalSpec manufacturer_code_signal() {
  return {.name = "ManufacturerCode",
          .start_bit = 0,
          .length = 11,
          .minimum = 0.0,
          .maximum = static_cast<double>(kMaxManufacturerCode),
          .not_available_raw = 2047,
          .comment =
              "Proprietary header: NMEA 2000 manufacturer code of the gateway (configured; "
              "2046 is an unregistered placeholder). A frame with another code is another "
              "maker's PGN and must not be decoded with this message. Bits 11-12 are "
              "reserved (1)."};
}

constexpr SignalSpec industry_code_signal() {
  return lookup_signal("IndustryCode", 13, 3, &industry_code_name,
                       "Proprietary header: industry group, always 4 (Marine).");
}

inline constexpr std::string_view kAngleWrapNote = " Sent reduced to -pi..pi.";

inline constexpr std::array kVesselHeadingSignals{
    sid_signal(),
    SignalSpec{.name = "Heading",
               .start_bit = 8,
               .length = 16,
               .scale = 0.0001,
               .minimum = 0.0,
               .maximum = 6.2831,
               .unit = "rad",
               .not_available_raw = 0xFFFF,
               .out_of_range = OutOfRange::wrap,
               .comment = "Heading of the vessel (body x axis), clockwise from north per "
                          "Reference, after the installation compensation. Raw 65534 (0xFFFE) = "
                          "error."},
    signed_angle("Deviation", 24, OutOfRange::wrap,
                 "Magnetic deviation, east positive: magnetic heading = compass heading + "
                 "deviation. Not available when Heading is already corrected for it. Raw 32766 "
                 "(0x7FFE) = error."),
    signed_angle("Variation", 40, OutOfRange::wrap,
                 "Magnetic variation (declination), east positive: true = magnetic + variation. "
                 "Raw 32766 (0x7FFE) = error."),
    lookup_signal("Reference", 56, 2, &lookup_wire_name<DirectionReference>,
                  "North reference of Heading: True or Magnetic. Bits 58-63 are reserved (1)."),
};

inline constexpr std::array kRateOfTurnSignals{
    sid_signal(),
    SignalSpec{.name = "Rate",
               .start_bit = 8,
               .length = 32,
               .is_signed = true,
               .scale = 3.125e-08,
               .minimum = -67.10886396875,
               .maximum = 67.108863875,
               .unit = "rad/s",
               .not_available_raw = 0x7FFFFFFF,
               .comment = "Rate of turn about the vertical axis, clockwise (to starboard) "
                          "positive. Raw 0x7FFFFFFE = error. Bits 40-63 are reserved (1)."},
};

inline constexpr std::array kAttitudeSignals{
    sid_signal(),
    signed_angle("Yaw", 8, OutOfRange::wrap,
                 "Yaw (heading) of the vessel, clockwise from north, -pi..pi. Raw 32766 "
                 "(0x7FFE) = error."),
    signed_angle("Pitch", 24, OutOfRange::not_available,
                 "Pitch, bow up positive. Raw 32766 (0x7FFE) = error."),
    signed_angle("Roll", 40, OutOfRange::wrap,
                 "Roll, starboard side down positive. Raw 32766 (0x7FFE) = error. Bits 56-63 are "
                 "reserved (1)."),
};

inline constexpr std::array kMagneticVariationSignals{
    sid_signal(),
    lookup_signal("Source", 8, 4, &lookup_wire_name<MagneticVariationSource>,
                  "Where the variation comes from; the gateway's configured declination is "
                  "Manual. Bits 12-15 are reserved (1)."),
    SignalSpec{.name = "AgeOfService",
               .start_bit = 16,
               .length = 16,
               .minimum = 0.0,
               .maximum = 65532.0,
               .unit = "d",
               .not_available_raw = 0xFFFF,
               .comment = "Date the variation is valid from, in days since 1970-01-01 (canboat "
                          "DATE). Raw 65534 (0xFFFE) = error."},
    signed_angle("Variation", 32, OutOfRange::wrap,
                 "Magnetic variation (declination), east positive. Raw 32766 (0x7FFE) = error. "
                 "Bits 48-63 are reserved (1)."),
};

inline constexpr std::array kCalibrationCommandSignals{
    manufacturer_code_signal(),
    industry_code_signal(),
    native_signal(MessageKind::gateway_command, "Opcode", 16),
    native_signal(MessageKind::gateway_command, "Sequence", 24,
                  "Chosen by the sender, echoed in CalibrationCommandAck; 255 is not-available "
                  "and makes the command Malformed."),
    native_signal(MessageKind::gateway_command, "Argument", 32),
};

inline constexpr std::array kCalibrationCommandAckSignals{
    manufacturer_code_signal(),
    industry_code_signal(),
    native_signal(MessageKind::gateway_command_ack, "Opcode", 16),
    native_signal(MessageKind::gateway_command_ack, "Sequence", 24),
    native_signal(MessageKind::gateway_command_ack, "Result", 32,
                  "Outcome: Ok, RejectedInState (not allowed in the current calibration state), "
                  "BadArgument, UnknownOpcode, NotAuthorized (wrong access key), Malformed (wrong "
                  "length, remote frame or not-available Sequence). Bits 40-63 are reserved (1)."),
};

inline constexpr std::array kCalibrationStatusSignals{
    manufacturer_code_signal(),
    industry_code_signal(),
    catalog_detail::enum_signal("State", 16, 4, &enum_wire_name<CalibrationState>,
                                "Calibration session state."),
    native_signal(MessageKind::calibration_status, "Progress", 20),
    SignalSpec{.name = "CoverageDeg",
               .start_bit = 28,
               .length = 12,
               .scale = 0.1,
               .minimum = 0.0,
               .maximum = 360.0,
               .unit = "deg",
               .not_available_raw = 0xFFF,
               .out_of_range = OutOfRange::saturate,
               .comment = "Heading arc covered by the collected samples."},
    native_signal(MessageKind::calibration_status, "Samples", 40),
    catalog_detail::enum_signal(
        "Reason", 56, 6, &enum_wire_name<Reason>,
        "First reason code of a Failed (or Poor) calibration; None otherwise. Bits 62-63 are "
        "reserved (1)."),
};

inline constexpr std::array kCalibrationResultSignals{
    manufacturer_code_signal(),
    industry_code_signal(),
    native_signal(MessageKind::calibration_result, "Alpha", 16),
    native_signal(MessageKind::calibration_result, "Beta", 32),
    native_signal(MessageKind::calibration_result, "Quality", 48),
    native_signal(MessageKind::calibration_result, "Active", 52,
                  "Yes when this calibration is the one applied to the output. Bits 54-63 are "
                  "reserved (1)."),
};

inline constexpr std::array kCalibrationResultSigmaSignals{
    manufacturer_code_signal(),
    industry_code_signal(),
    native_signal(MessageKind::calibration_result, "SigmaAlpha", 16),
    native_signal(MessageKind::calibration_result, "SigmaBeta", 29),
    native_signal(MessageKind::calibration_result, "Quality", 42),
    native_signal(MessageKind::calibration_result, "Active", 46,
                  "Yes when this calibration is the one applied to the output. Bits 48-63 are "
                  "reserved (1)."),
};

inline constexpr std::array kCompassFieldSignals{
    manufacturer_code_signal(),
    industry_code_signal(),
    native_signal(MessageKind::compass_field, "FieldX", 16),
    native_signal(MessageKind::compass_field, "FieldY", 32),
    native_signal(MessageKind::compass_field, "FieldZ", 48),
};

inline constexpr std::array kCompassFieldRawSignals{
    manufacturer_code_signal(),
    industry_code_signal(),
    native_signal(MessageKind::compass_field_raw, "RawFieldX", 16),
    native_signal(MessageKind::compass_field_raw, "RawFieldY", 32),
    native_signal(MessageKind::compass_field_raw, "RawFieldZ", 48),
};

inline constexpr std::array kHeartbeatSignals{
    SignalSpec{.name = "DataTransmitOffset",
               .start_bit = 0,
               .length = 16,
               .scale = 0.01,
               .minimum = 0.0,
               .maximum = 655.32,
               .unit = "s",
               .not_available_raw = 0xFFFF,
               .comment = "The heartbeat's transmission interval (canboat's 'Data transmit "
                          "offset')."},
    SignalSpec{.name = "SequenceCounter",
               .start_bit = 16,
               .length = 8,
               .minimum = 0.0,
               .maximum = 252.0,
               .not_available_raw = 255,
               .out_of_range = OutOfRange::wrap,
               .comment = "Heartbeat counter, 0..252 then 0 again."},
    lookup_signal("Controller1State", 24, 2, &lookup_wire_name<ControllerState>,
                  "State of the first CAN controller."),
    lookup_signal("Controller2State", 26, 2, &lookup_wire_name<ControllerState>,
                  "State of the second CAN controller (not available: there is none)."),
    lookup_signal("EquipmentStatus", 28, 2, &lookup_wire_name<EquipmentStatus>,
                  "Operational or Fault. Bits 30-63 are reserved (1)."),
};

inline constexpr std::array kIsoAcknowledgementSignals{
    lookup_signal("Control", 0, 8, &lookup_wire_name<IsoControl>,
                  "ACK, NAK, Access Denied or Address Busy."),
    SignalSpec{.name = "GroupFunction",
               .start_bit = 8,
               .length = 8,
               .minimum = 0.0,
               .maximum = 252.0,
               .not_available_raw = 255,
               .comment = "Group function value being acknowledged; 255 when not applicable. Bits "
                          "16-39 are reserved (1)."},
    SignalSpec{.name = "PGN",
               .start_bit = 40,
               .length = 24,
               .minimum = 0.0,
               .maximum = 262143.0,
               .not_available_raw = 0xFFFFFF,
               .comment = "The PGN the acknowledgement is about."},
};

inline constexpr std::array kIsoRequestSignals{
    SignalSpec{.name = "PGN",
               .start_bit = 0,
               .length = 24,
               .minimum = 0.0,
               .maximum = 262143.0,
               .not_available_raw = 0xFFFFFF,
               .comment = "The PGN requested."},
};

}  // namespace n2k_catalog_detail

// The catalog, indexed by N2kMessageKind. Default priorities: canboat's for the standard PGNs;
// the gateway's proprietary PGNs: commands and acks 6, calibration status and result 6 (J1939's
// default for non-control data), magnetic field 3 (like Attitude: sensor data at 10 Hz).
inline constexpr std::array<N2kMessageSpec, kN2kMessageKindCount> kN2kCatalog{{
    {.kind = N2kMessageKind::vessel_heading,
     .name = "VesselHeading",
     .pgn = kPgnVesselHeading,
     .priority = 2,
     .cycle_time_ms = 100,
     .comment = "NMEA 2000 PGN 127250 Vessel Heading: the compensated heading, one per compass "
                "sample (nominally 10 Hz).",
     .signals = n2k_catalog_detail::kVesselHeadingSignals},
    {.kind = N2kMessageKind::rate_of_turn,
     .name = "RateOfTurn",
     .pgn = kPgnRateOfTurn,
     .priority = 2,
     .cycle_time_ms = 100,
     .comment = "NMEA 2000 PGN 127251 Rate of Turn.",
     .signals = n2k_catalog_detail::kRateOfTurnSignals},
    {.kind = N2kMessageKind::attitude,
     .name = "Attitude",
     .pgn = kPgnAttitude,
     .priority = 3,
     .cycle_time_ms = 1000,
     .comment = "NMEA 2000 PGN 127257 Attitude (canboat's default interval 1000 ms; the gateway "
                "may send it faster).",
     .signals = n2k_catalog_detail::kAttitudeSignals},
    {.kind = N2kMessageKind::magnetic_variation,
     .name = "MagneticVariation",
     .pgn = kPgnMagneticVariation,
     .priority = 7,
     .cycle_time_ms = 1000,
     .comment = "NMEA 2000 PGN 127258 Magnetic Variation: the configured declination.",
     .signals = n2k_catalog_detail::kMagneticVariationSignals},
    {.kind = N2kMessageKind::calibration_command,
     .name = "CalibrationCommand",
     .pgn = kPgnProprietaryAddressed,
     .priority = 6,
     .sender = Sender::service_tool,
     .direction = N2kDirection::to_gateway,
     .proprietary = true,
     .comment = "Proprietary PGN 61184 addressed to the gateway: a calibration command, as the "
                "native GatewayCommand. Every frame with the gateway's manufacturer code is "
                "answered by one CalibrationCommandAck to its sender.",
     .signals = n2k_catalog_detail::kCalibrationCommandSignals},
    {.kind = N2kMessageKind::calibration_command_ack,
     .name = "CalibrationCommandAck",
     .pgn = kPgnProprietaryAddressed,
     .priority = 6,
     .direction = N2kDirection::to_tool,
     .proprietary = true,
     .comment = "Proprietary PGN 61184 addressed to the sender of a CalibrationCommand: its "
                "answer, as the native GatewayCommandAck.",
     .signals = n2k_catalog_detail::kCalibrationCommandAckSignals},
    {.kind = N2kMessageKind::calibration_status,
     .name = "CalibrationStatus",
     .pgn = kPgnCalibrationStatus,
     .priority = 6,
     .proprietary = true,
     .cycle_time_ms = 5000,
     .fast_cycle_time_ms = 500,
     .comment = "Proprietary PGN 65285 (0xFF05): calibration session status, as the native "
                "CalibrationStatus: every 500 ms (GenMsgCycleTimeFast) while a calibration "
                "collects or computes, else every 5000 ms, and on every state change.",
     .signals = n2k_catalog_detail::kCalibrationStatusSignals},
    {.kind = N2kMessageKind::calibration_result,
     .name = "CalibrationResult",
     .pgn = kPgnCalibrationResult,
     .priority = 6,
     .proprietary = true,
     .comment = "Proprietary PGN 65286 (0xFF06): the misalignment angles of a calibration "
                "result, with CalibrationResultSigma sent right after it: when a result is ready, "
                "after a commit or revert, and on RequestStatus.",
     .signals = n2k_catalog_detail::kCalibrationResultSignals},
    {.kind = N2kMessageKind::calibration_result_sigma,
     .name = "CalibrationResultSigma",
     .pgn = kPgnCalibrationResultSigma,
     .priority = 6,
     .proprietary = true,
     .comment = "Proprietary PGN 65288 (0xFF08): the uncertainties of the calibration result in "
                "CalibrationResult, with its Quality and Active again so that each frame is "
                "self-describing.",
     .signals = n2k_catalog_detail::kCalibrationResultSigmaSignals},
    {.kind = N2kMessageKind::compass_field,
     .name = "CompassField",
     .pgn = kPgnCompassField,
     .priority = 3,
     .proprietary = true,
     .cycle_time_ms = 100,
     .comment = "Proprietary PGN 65281 (0xFF01): magnetic field in the body (vessel) frame, "
                "compensated, one per compass sample.",
     .signals = n2k_catalog_detail::kCompassFieldSignals},
    {.kind = N2kMessageKind::compass_field_raw,
     .name = "CompassFieldRaw",
     .pgn = kPgnCompassFieldRaw,
     .priority = 3,
     .proprietary = true,
     .cycle_time_ms = 100,
     .comment = "Proprietary PGN 65282 (0xFF02): magnetic field in the sensor frame, "
                "uncompensated, one per compass sample (can be disabled).",
     .signals = n2k_catalog_detail::kCompassFieldRawSignals},
    {.kind = N2kMessageKind::heartbeat,
     .name = "Heartbeat",
     .pgn = kPgnHeartbeat,
     .priority = 7,
     .in_dbc = false,
     .cycle_time_ms = 60000,
     .comment = "NMEA 2000 PGN 126993 Heartbeat.",
     .signals = n2k_catalog_detail::kHeartbeatSignals},
    {.kind = N2kMessageKind::iso_acknowledgement,
     .name = "IsoAcknowledgement",
     .pgn = kPgnIsoAcknowledgement,
     .priority = 6,
     .in_dbc = false,
     .comment = "ISO 11783 PGN 59392 ISO Acknowledgement.",
     .signals = n2k_catalog_detail::kIsoAcknowledgementSignals},
    {.kind = N2kMessageKind::iso_request,
     .name = "IsoRequest",
     .pgn = kPgnIsoRequest,
     .priority = 6,
     .in_dbc = false,
     .dlc = 3,
     .comment = "ISO 11783 PGN 59904 ISO Request (3 data bytes).",
     .signals = n2k_catalog_detail::kIsoRequestSignals},
}};

constexpr const N2kMessageSpec& n2k_message_spec(N2kMessageKind kind) noexcept {
  return kN2kCatalog[static_cast<std::size_t>(kind)];
}

// The position of signal `name` in message `kind`, at compile time only (see signal_index).
consteval std::size_t n2k_signal_index(N2kMessageKind kind, std::string_view name) {
  const auto signals = n2k_message_spec(kind).signals;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].name == name) return i;
  }
  throw "no such signal in the NMEA 2000 catalog";
}

}  // namespace cgw::can::n2k
