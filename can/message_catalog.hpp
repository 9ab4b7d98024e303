// The message catalog: the ONE description of the gateway's native CAN protocol. The codec
// (can/signal_codec.hpp, can/messages.hpp), the DBC text (can/dbc_writer.hpp, shipped as
// dbc/compass_gateway.dbc) and the decoder tool are all generated from these tables, and the VAL_
// tables come from the wire enums (can/protocol_enums.hpp), so none of them can disagree.
//
// Units on the bus (docs/conventions.md): angles in degrees, heading clockwise from north, pitch
// nose-up and roll right-side-down positive; magnetic field in microtesla ("uT" in the DBC, ASCII
// because DBC files are Latin-1). CompassField is in the body (carrier) frame after the
// installation compensation m_b = M(alpha, beta)^T m_s; CompassFieldRaw is the sensor frame m_s.
// Every signal has a not-available raw value (J1939 style: all ones, or the largest positive value
// of a signed signal), sent when the datum is missing or stale; documented per signal in CM_ --
// except the cumulative wrapping counters of GatewayCounters and GatewayDrops, whose every raw
// value is a count (SignalSpec::has_not_available).
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "can/protocol_enum_names.hpp"
#include "can/signal_spec.hpp"

namespace cgw::can {

// Bumped when the wire format changes incompatibly; written into the DBC's VERSION line.
// 2: the 29-bit GatewayCommand/GatewayCommandAck moved from Proprietary B (PGN 0xFF43/0xFF44, the
// gateway's own address as source) to addressed Proprietary A (0xEF00, the tool's address), and a
// base covers 16 slots (alignment 0x100 / 0x1000 instead of 0x80 / 0x800); GatewayCounters and
// GatewayDrops were added.
inline constexpr std::string_view kProtocolVersion = "2";

namespace catalog_detail {

// Shorthands for the recurring signal kinds (they keep each table row to its essentials).

// An enumeration: valid raw values span its lowest to highest named value.
constexpr SignalSpec enum_signal(std::string_view name, std::uint8_t start, std::uint8_t length,
                                 ValueNameFn names, std::string_view comment) {
  const std::int64_t na = (std::int64_t{1} << length) - 1;
  std::int64_t lo = na;
  std::int64_t hi = 0;
  for (std::int64_t raw = 0; raw < na; ++raw) {
    if (names(raw).empty()) continue;
    lo = raw < lo ? raw : lo;
    hi = raw;
  }
  return {.name = name,
          .start_bit = start,
          .length = length,
          .minimum = static_cast<double>(lo),
          .maximum = static_cast<double>(hi),
          .not_available_raw = na,
          .value_name = names,
          .comment = comment};
}

// An opcode field: any raw value but the not-available one is carried (and echoed), so a
// gateway can answer an opcode it does not know with UnknownOpcode.
constexpr SignalSpec opcode_signal(std::uint8_t start, std::string_view comment) {
  return {.name = "Opcode",
          .start_bit = start,
          .length = 8,
          .minimum = 0.0,
          .maximum = 254.0,
          .not_available_raw = 255,
          .value_name = &enum_wire_name<Opcode>,
          .comment = comment};
}

constexpr SignalSpec flag_signal(std::string_view name, std::uint8_t start,
                                 std::string_view comment) {
  return {.name = name,
          .start_bit = start,
          .length = 2,
          .minimum = 0.0,
          .maximum = 1.0,
          .not_available_raw = 3,
          .value_name = &flag_wire_name,
          .comment = comment};
}

constexpr SignalSpec count_signal(std::string_view name, std::uint8_t start, std::uint8_t length,
                                  std::string_view unit, std::string_view comment) {
  return {.name = name,
          .start_bit = start,
          .length = length,
          .minimum = 0.0,
          .maximum = static_cast<double>((std::uint64_t{1} << length) - 2u),
          .unit = unit,
          .not_available_raw = static_cast<std::int64_t>((std::uint64_t{1} << length) - 1u),
          .out_of_range = OutOfRange::saturate,
          .comment = comment};
}

// A cumulative count since start-up, wrapping modulo 2^length: every raw value is a count, so
// there is no not-available value (a receiver differences two frames modulo 2^length).
constexpr SignalSpec cumulative_signal(std::string_view name, std::uint8_t start,
                                       std::uint8_t length, std::string_view comment) {
  return {.name = name,
          .start_bit = start,
          .length = length,
          .minimum = 0.0,
          .maximum = static_cast<double>((std::uint64_t{1} << length) - 1u),
          .has_not_available = false,
          .out_of_range = OutOfRange::wrap,
          .comment = comment};
}

constexpr SignalSpec counter_signal(std::uint8_t start, std::string_view comment) {
  return {.name = "Counter",
          .start_bit = start,
          .length = 8,
          .minimum = 0.0,
          .maximum = 254.0,
          .not_available_raw = 255,
          .out_of_range = OutOfRange::wrap,
          .comment = comment};
}

// int16 field component, 0.01 uT: [-327.68, 327.66] uT, 0x7FFF = not available.
constexpr SignalSpec field_signal(std::string_view name, std::uint8_t start,
                                  std::string_view comment) {
  return {.name = name,
          .start_bit = start,
          .length = 16,
          .is_signed = true,
          .scale = 0.01,
          .minimum = -327.68,
          .maximum = 327.66,
          .unit = "uT",
          .not_available_raw = 0x7FFF,
          .comment = comment};
}

inline constexpr std::string_view kSampleCounterComment =
    "Sample counter, 0..254 then 0 again: the same value in CompassHeading, CompassField and "
    "CompassFieldRaw of one compass sample; a gap shows lost frames or samples.";

inline constexpr std::array kCompassHeadingSignals{
    SignalSpec{.name = "Heading",
               .start_bit = 0,
               .length = 16,
               .scale = 0.01,
               .minimum = 0.0,
               .maximum = 359.99,
               .unit = "deg",
               .not_available_raw = 0xFFFF,
               .out_of_range = OutOfRange::wrap,
               .comment = "Heading of the carrier (body x axis), clockwise from north, after the "
                          "installation compensation; north per HeadingReference."},
    SignalSpec{.name = "Pitch",
               .start_bit = 16,
               .length = 15,
               .is_signed = true,
               .scale = 0.01,
               .minimum = -90.0,
               .maximum = 90.0,
               .unit = "deg",
               .not_available_raw = 0x3FFF,
               .comment = "Pitch of the carrier, nose up positive."},
    SignalSpec{.name = "Roll",
               .start_bit = 31,
               .length = 16,
               .is_signed = true,
               .scale = 0.01,
               .minimum = -180.0,
               .maximum = 180.0,
               .unit = "deg",
               .not_available_raw = 0x7FFF,
               .comment = "Roll of the carrier, right side down positive."},
    enum_signal("HeadingReference", 47, 2, &enum_wire_name<HeadingReference>,
                "North reference of Heading: Magnetic, or True = magnetic plus the configured "
                "declination (east positive)."),
    flag_signal("Compensated", 49,
                "Yes when the installation (misalignment) compensation of a committed "
                "calibration is applied to Heading, Pitch and Roll."),
    flag_signal("LevelAssumed", 51,
                "Yes when Heading was computed from the magnetic field without tilt data in the "
                "same sample, i.e. assuming the carrier level."),
    enum_signal("SensorState", 53, 3, &enum_wire_name<SensorState>,
                "State of the serial compass: Ok, NoData (connected but no valid sample), "
                "Disconnected, DeviceAlarm (the device flags its reading unusable)."),
    counter_signal(56, kSampleCounterComment),
};

inline constexpr std::array kCompassFieldSignals{
    field_signal("FieldX", 0, "Magnetic field along body x (forward), compensated."),
    field_signal("FieldY", 16, "Magnetic field along body y (right), compensated."),
    field_signal("FieldZ", 32, "Magnetic field along body z (down), compensated."),
    counter_signal(48, kSampleCounterComment),
};

inline constexpr std::array kCompassFieldRawSignals{
    field_signal("RawFieldX", 0, "Magnetic field along sensor X, as measured (uncompensated)."),
    field_signal("RawFieldY", 16, "Magnetic field along sensor Y, as measured (uncompensated)."),
    field_signal("RawFieldZ", 32, "Magnetic field along sensor Z, as measured (uncompensated)."),
    counter_signal(48, kSampleCounterComment),
};

inline constexpr std::array kGatewayCommandSignals{
    opcode_signal(
        0,
        "What to do. Argument per opcode: StartCalibration = session timeout in s (0 = "
        "configured default); FinishCalibration, AbortCalibration, RequestStatus = unused "
        "(0 or not available); CommitCalibration, RevertCalibration = access key when one "
        "is configured, else 0; SetDeclination = declination in 0.01 deg, east positive, "
        "-18000..18000."),
    SignalSpec{.name = "Sequence",
               .start_bit = 8,
               .length = 8,
               .minimum = 0.0,
               .maximum = 254.0,
               .not_available_raw = 255,
               .comment = "Chosen by the sender, echoed in GatewayCommandAck; 255 is "
                          "not-available and makes the command Malformed."},
    SignalSpec{.name = "Argument",
               .start_bit = 32,
               .length = 32,
               .is_signed = true,
               .minimum = -2147483648.0,
               .maximum = 2147483646.0,
               .not_available_raw = 0x7FFFFFFF,
               .comment = "Opcode-specific argument, see Opcode."},
};

inline constexpr std::array kGatewayCommandAckSignals{
    opcode_signal(0,
                  "Opcode of the acknowledged command, echoed (not available when the command "
                  "frame was too short to carry one)."),
    SignalSpec{.name = "Sequence",
               .start_bit = 8,
               .length = 8,
               .minimum = 0.0,
               .maximum = 254.0,
               .not_available_raw = 255,
               .comment = "Sequence of the acknowledged command, echoed."},
    enum_signal("Result", 16, 8, &enum_wire_name<CommandResult>,
                "Outcome: Ok, RejectedInState (not allowed in the current calibration state), "
                "BadArgument, UnknownOpcode, NotAuthorized (wrong access key), Malformed (wrong "
                "length, remote frame or not-available Sequence)."),
};

inline constexpr std::array kCalibrationStatusSignals{
    enum_signal("State", 0, 8, &enum_wire_name<CalibrationState>, "Calibration session state."),
    SignalSpec{.name = "Progress",
               .start_bit = 8,
               .length = 8,
               .scale = 0.5,
               .minimum = 0.0,
               .maximum = 100.0,
               .unit = "%",
               .not_available_raw = 255,
               .out_of_range = OutOfRange::saturate,
               .comment = "Progress of the running collection towards the required coverage."},
    SignalSpec{.name = "CoverageDeg",
               .start_bit = 16,
               .length = 16,
               .scale = 0.01,
               .minimum = 0.0,
               .maximum = 360.0,
               .unit = "deg",
               .not_available_raw = 0xFFFF,
               .out_of_range = OutOfRange::saturate,
               .comment = "Heading arc covered by the collected samples."},
    count_signal("Samples", 32, 16, "", "Samples collected in the session."),
    enum_signal("Reason", 48, 8, &enum_wire_name<Reason>,
                "First reason code of a Failed (or Poor) calibration; None otherwise."),
};

inline constexpr std::array kCalibrationResultSignals{
    SignalSpec{.name = "Alpha",
               .start_bit = 0,
               .length = 16,
               .is_signed = true,
               .scale = 0.001,
               .minimum = -32.768,
               .maximum = 32.766,
               .unit = "deg",
               .not_available_raw = 0x7FFF,
               .comment =
                   "Misalignment alpha: rotation of the sensor about body y, "
                   "M(alpha, beta) = Rx(beta) Ry(alpha), m_s = M m_b (docs/conventions.md)."},
    SignalSpec{.name = "Beta",
               .start_bit = 16,
               .length = 16,
               .is_signed = true,
               .scale = 0.001,
               .minimum = -32.768,
               .maximum = 32.766,
               .unit = "deg",
               .not_available_raw = 0x7FFF,
               .comment = "Misalignment beta: rotation of the sensor about body x."},
    SignalSpec{.name = "SigmaAlpha",
               .start_bit = 32,
               .length = 13,
               .scale = 0.0005,
               .minimum = 0.0,
               .maximum = 4.095,
               .unit = "deg",
               .not_available_raw = 0x1FFF,
               .out_of_range = OutOfRange::saturate,
               .comment = "Estimated 1-sigma uncertainty of Alpha."},
    SignalSpec{.name = "SigmaBeta",
               .start_bit = 45,
               .length = 13,
               .scale = 0.0005,
               .minimum = 0.0,
               .maximum = 4.095,
               .unit = "deg",
               .not_available_raw = 0x1FFF,
               .out_of_range = OutOfRange::saturate,
               .comment = "Estimated 1-sigma uncertainty of Beta."},
    enum_signal("Quality", 58, 4, &enum_wire_name<Quality>,
                "Verdict of the diagnostics on this result: Good, Poor (usable, see Reason), "
                "Rejected (not usable)."),
    flag_signal("Active", 62, "Yes when this calibration is the one applied to the output."),
};

inline constexpr std::array kGatewayHealthSignals{
    count_signal("Uptime", 0, 24, "s", "Time since the gateway started."),
    enum_signal("SensorState", 24, 3, &enum_wire_name<SensorState>,
                "State of the serial compass, as in CompassHeading."),
    enum_signal("BusState", 27, 3, &enum_wire_name<BusState>,
                "State of the CAN controller as seen from its error frames, or Down while the "
                "interface is down or gone."),
    enum_signal("CalibrationFile", 30, 3, &enum_wire_name<CalibrationFileState>,
                "The calibration file found at start-up: Ok, Missing, OtherSensor (made with "
                "another sensor) or Corrupt; in the last three cases the output is "
                "uncompensated until a calibration is committed."),
    count_signal("SerialLinesAccepted", 33, 8, "",
                 "Serial lines accepted since the previous GatewayHealth."),
    count_signal("SerialLinesRejected", 41, 8, "",
                 "Serial lines rejected (checksum, syntax, range) since the previous "
                 "GatewayHealth."),
    count_signal("CanFramesDropped", 49, 8, "",
                 "CAN frames not sent since the previous GatewayHealth: superseded in the send "
                 "queue, evicted, refused or failed."),
    count_signal("CommandsRejected", 57, 7, "",
                 "GatewayCommand frames answered with a Result other than Ok since the previous "
                 "GatewayHealth."),
};

// Cumulative since start-up, so no count is lost between frames and none saturates (GatewayHealth
// counts per period and saturates at 254: it cannot report 20,000 lines/s).
inline constexpr std::array kGatewayCountersSignals{
    cumulative_signal("SerialLinesAccepted", 0, 32, "Serial lines accepted since start-up."),
    cumulative_signal("SerialLinesRejected", 32, 32,
                      "Serial lines rejected (checksum, syntax, range) since start-up."),
};

// 16 bits are enough: a bus carries fewer than 10,000 frames/s, so the difference of two frames
// one second apart, taken modulo 2^16, is exact.
inline constexpr std::array kGatewayDropsSignals{
    cumulative_signal("CanRxDroppedKernel", 0, 16,
                      "CAN frames the kernel dropped from the gateway's full receive queue "
                      "(SO_RXQ_OVFL) since start-up."),
    cumulative_signal("CommandsDroppedBudget", 16, 16,
                      "Command and request frames dropped unanswered because their sender "
                      "exceeded its per-source budget, since start-up."),
    cumulative_signal("CanFramesDropped", 32, 16,
                      "CAN frames not sent (superseded in the send queue, evicted, refused or "
                      "failed) since start-up."),
    cumulative_signal("CommandsRejected", 48, 16,
                      "GatewayCommand frames answered with a Result other than Ok since "
                      "start-up."),
};

// ---- CompassIntegrity: three pages behind the multiplexor Page ----------------------------------

constexpr SignalSpec on_page(SignalSpec s, IntegrityPage page) {
  s.page = static_cast<std::int16_t>(page);
  return s;
}

// An estimated mount angle: int14, 0.01 deg, [-81.92, 81.90], 0x1FFF = not available.
constexpr SignalSpec mount_angle_signal(std::string_view name, std::uint8_t start,
                                        IntegrityPage page, std::string_view comment) {
  return on_page({.name = name,
                  .start_bit = start,
                  .length = 14,
                  .is_signed = true,
                  .scale = 0.01,
                  .minimum = -81.92,
                  .maximum = 81.90,
                  .unit = "deg",
                  .not_available_raw = 0x1FFF,
                  .comment = comment},
                 page);
}

// The 1-sigma of an estimated mount angle: 0.01 deg, [0, 2.54], saturating ("at least").
constexpr SignalSpec mount_sigma_signal(std::string_view name, std::uint8_t start,
                                        IntegrityPage page, std::string_view comment) {
  return on_page({.name = name,
                  .start_bit = start,
                  .length = 8,
                  .scale = 0.01,
                  .minimum = 0.0,
                  .maximum = 2.54,
                  .unit = "deg",
                  .not_available_raw = 0xFF,
                  .out_of_range = OutOfRange::saturate,
                  .comment = comment},
                 page);
}

inline constexpr std::array kCompassIntegritySignals{
    [] {
      SignalSpec page = enum_signal("Page", 0, 4, &enum_wire_name<IntegrityPage>,
                                    "Which part of the integrity report this frame carries: "
                                    "Mount, Tilt or Disturbance (the multiplexor).");
      page.multiplexor = true;
      return page;
    }(),
    on_page(enum_signal("MountState", 4, 3, &enum_wire_name<MountState>,
                        "The mount monitor's verdict on the committed calibration, from "
                        "ordinary driving: Unknown (not enough turning yet), Consistent, "
                        "ShiftSuspected (the mount moved; MountAlpha/MountBeta estimate the new "
                        "one, AdoptMonitorEstimate commits it), NoReference (no calibration with "
                        "a swing to compare with)."),
            IntegrityPage::mount),
    mount_angle_signal("MountAlpha", 7, IntegrityPage::mount,
                       "The monitor's estimate of the misalignment alpha from the turning in "
                       "its window (as CalibrationResult.Alpha)."),
    mount_angle_signal("MountBeta", 21, IntegrityPage::mount,
                       "The monitor's estimate of the misalignment beta."),
    mount_sigma_signal("MountSigmaAlpha", 35, IntegrityPage::mount,
                       "Estimated 1-sigma uncertainty of MountAlpha."),
    mount_sigma_signal("MountSigmaBeta", 43, IntegrityPage::mount,
                       "Estimated 1-sigma uncertainty of MountBeta."),
    on_page(SignalSpec{.name = "WindowTurning",
                       .start_bit = 51,
                       .length = 13,
                       .minimum = 0.0,
                       .maximum = 8190.0,
                       .unit = "deg",
                       .not_available_raw = 0x1FFF,
                       .out_of_range = OutOfRange::saturate,
                       .comment = "Accumulated turning in the monitor's window (its forgetting "
                                  "horizon), the current block included."},
            IntegrityPage::mount),
    mount_angle_signal("TiltAlpha", 4, IntegrityPage::tilt,
                       "Alpha estimated from the long-run mean of the device's measured tilt "
                       "over driving (roads are level on average); not available without tilt "
                       "data."),
    mount_angle_signal("TiltBeta", 18, IntegrityPage::tilt,
                       "Beta estimated from the long-run mean tilt."),
    mount_sigma_signal("TiltSigmaAlpha", 32, IntegrityPage::tilt,
                       "Estimated 1-sigma uncertainty of TiltAlpha."),
    mount_sigma_signal("TiltSigmaBeta", 40, IntegrityPage::tilt,
                       "Estimated 1-sigma uncertainty of TiltBeta."),
    on_page(flag_signal("EstimatesDisagree", 48,
                        "Yes when the magnetic (Mount) and the tilt estimate differ by more "
                        "than 4 combined sigma on either angle: the accelerometer and the "
                        "magnetometer are not aligned with each other, or one of them moved."),
            IntegrityPage::tilt),
    on_page(flag_signal("Disturbed", 4,
                        "Yes while the field departs from the calibration's in magnitude or "
                        "inclination (a steel structure, a passing truck): Heading is the "
                        "measured one, degraded, and CompassHeading.SensorState is "
                        "FieldDisturbed."),
            IntegrityPage::disturbance),
    on_page(SignalSpec{.name = "MagnitudeDeviation",
                       .start_bit = 6,
                       .length = 12,
                       .is_signed = true,
                       .scale = 0.05,
                       .minimum = -102.4,
                       .maximum = 102.3,
                       .unit = "uT",
                       .not_available_raw = 0x7FF,
                       .out_of_range = OutOfRange::saturate,
                       .comment = "Field magnitude of the latest sample minus the calibration's."},
            IntegrityPage::disturbance),
    on_page(SignalSpec{.name = "InclinationDeviation",
                       .start_bit = 18,
                       .length = 13,
                       .is_signed = true,
                       .scale = 0.05,
                       .minimum = -204.8,
                       .maximum = 204.7,
                       .unit = "deg",
                       .not_available_raw = 0xFFF,
                       .out_of_range = OutOfRange::saturate,
                       .comment = "Field inclination (dip) of the latest sample minus the "
                                  "calibration's."},
            IntegrityPage::disturbance),
    on_page(SignalSpec{.name = "HeadingSigma",
                       .start_bit = 31,
                       .length = 11,
                       .scale = 0.05,
                       .minimum = 0.0,
                       .maximum = 102.3,
                       .unit = "deg",
                       .not_available_raw = 0x7FF,
                       .out_of_range = OutOfRange::saturate,
                       .comment = "Estimated 1-sigma uncertainty of CompassHeading.Heading: the "
                                  "calibration's sigma, the noise and, while Disturbed, the "
                                  "heading error the observed deviation could cause (and a "
                                  "suspected mount shift)."},
            IntegrityPage::disturbance),
    on_page(count_signal("Disturbances", 42, 16, "",
                         "Disturbances detected (the flag raised) since start-up."),
            IntegrityPage::disturbance),
};

}  // namespace catalog_detail

// The catalog, indexed by MessageKind.
inline constexpr std::array<MessageSpec, kMessageKindCount> kMessageCatalog{{
    {.kind = MessageKind::compass_heading,
     .name = "CompassHeading",
     .cycle_time_ms = 100,
     .comment = "Compensated heading and attitude of the carrier, one per compass sample "
                "(nominally 10 Hz).",
     .signals = catalog_detail::kCompassHeadingSignals},
    {.kind = MessageKind::compass_field,
     .name = "CompassField",
     .cycle_time_ms = 100,
     .comment = "Magnetic field in the body (carrier) frame, compensated, one per sample.",
     .signals = catalog_detail::kCompassFieldSignals},
    {.kind = MessageKind::compass_field_raw,
     .name = "CompassFieldRaw",
     .cycle_time_ms = 100,
     .comment = "Magnetic field in the sensor frame, uncompensated, one per sample (can be "
                "disabled). Enough to calibrate offline from a candump -L log.",
     .signals = catalog_detail::kCompassFieldRawSignals},
    {.kind = MessageKind::gateway_command,
     .name = "GatewayCommand",
     .sender = Sender::service_tool,
     .comment = "Command to the gateway whose node id is in the identifier (29-bit: its "
                "destination address; the source is the sender's own address); every frame is "
                "answered by one GatewayCommandAck.",
     .signals = catalog_detail::kGatewayCommandSignals},
    {.kind = MessageKind::gateway_command_ack,
     .name = "GatewayCommandAck",
     .comment = "Answer to every GatewayCommand frame addressed to this node (29-bit: "
                "addressed to the command's sender).",
     .signals = catalog_detail::kGatewayCommandAckSignals},
    {.kind = MessageKind::calibration_status,
     .name = "CalibrationStatus",
     .cycle_time_ms = 5000,
     .fast_cycle_time_ms = 500,
     .comment = "Calibration session status: every 500 ms (GenMsgCycleTimeFast) while a "
                "calibration collects or computes, else every 5000 ms, and on every state change.",
     .signals = catalog_detail::kCalibrationStatusSignals},
    {.kind = MessageKind::calibration_result,
     .name = "CalibrationResult",
     .comment = "A calibration result: sent when a result is ready, after a commit or revert, "
                "and on RequestStatus.",
     .signals = catalog_detail::kCalibrationResultSignals},
    {.kind = MessageKind::gateway_health,
     .name = "GatewayHealth",
     .cycle_time_ms = 1000,
     .comment = "Gateway health, once a second. Its counts are per period and saturate; "
                "GatewayCounters and GatewayDrops carry cumulative ones.",
     .signals = catalog_detail::kGatewayHealthSignals},
    {.kind = MessageKind::gateway_counters,
     .name = "GatewayCounters",
     .cycle_time_ms = 1000,
     .comment = "Cumulative serial line counts since start-up, once a second; they wrap modulo "
                "2^32: the count between two frames is their difference modulo 2^32.",
     .signals = catalog_detail::kGatewayCountersSignals},
    {.kind = MessageKind::gateway_drops,
     .name = "GatewayDrops",
     .cycle_time_ms = 1000,
     .comment = "Cumulative counts of frames lost or refused since start-up, once a second; they "
                "wrap modulo 2^16: the count between two frames is their difference modulo 2^16.",
     .signals = catalog_detail::kGatewayDropsSignals},
    {.kind = MessageKind::compass_integrity,
     .name = "CompassIntegrity",
     .cycle_time_ms = 1000,
     .fast_cycle_time_ms = 200,
     .comment = "Compass integrity while driving (docs/calibration.md): the mount monitor, the "
                "tilt-based mount estimate and the field disturbance detector, one page each "
                "(multiplexor Page). Every page once a second and at once when its state "
                "changes; the Disturbance page every 200 ms (GenMsgCycleTimeFast) while "
                "Disturbed.",
     .signals = catalog_detail::kCompassIntegritySignals},
}};

constexpr const MessageSpec& message_spec(MessageKind kind) noexcept {
  return kMessageCatalog[static_cast<std::size_t>(kind)];
}

// The position of signal `name` in message `kind`, at compile time only: an unknown name does not
// compile (the typed codecs bind their fields this way, so renaming a signal breaks their build).
consteval std::size_t signal_index(MessageKind kind, std::string_view name) {
  const auto signals = message_spec(kind).signals;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].name == name) return i;
  }
  throw "no such signal in the message catalog";  // reaching this is not a constant expression
}

}  // namespace cgw::can
