#include "can/messages.hpp"

#include <array>

#include "can/message_catalog.hpp"
#include "can/signal_codec.hpp"

namespace cgw::can {
namespace {

template <class E>
std::optional<double> as_physical(E e) noexcept {
  return static_cast<double>(static_cast<std::int64_t>(e));
}
template <class T>
std::optional<double> as_physical(const std::optional<T>& v) noexcept {
  if (!v) return std::nullopt;
  return static_cast<double>(*v);
}

// Collects raw values by signal index (bound by name at compile time, see signal_index) and
// builds the frame; signals never set stay not-available.
template <MessageKind K>
class FrameBuilder {
 public:
  FrameBuilder() noexcept {
    for (std::size_t i = 0; i < spec().signals.size(); ++i) {
      raw_[i] = missing_raw(spec().signals[i]);
    }
  }
  FrameBuilder& set(std::size_t index, std::optional<double> physical) noexcept {
    raw_[index] = to_raw(spec().signals[index], physical);
    return *this;
  }
  can_frame build(const IdScheme& ids) const noexcept {
    return encode_raw(spec(), ids,
                      std::span<const std::int64_t>(raw_.data(), spec().signals.size()));
  }

 private:
  static constexpr const MessageSpec& spec() noexcept { return message_spec(K); }
  std::array<std::int64_t, kMaxSignalsPerMessage> raw_{};
};

// Reads signals of a frame already checked to be message K of our node.
template <MessageKind K>
class FrameReader {
 public:
  explicit FrameReader(const can_frame& f) noexcept
      : decoded_(decode_signals(message_spec(K), f)) {}
  std::optional<double> value(std::size_t index) const noexcept {
    return decoded_.values[index].value();
  }
  std::int64_t raw(std::size_t index) const noexcept { return decoded_.values[index].raw; }
  template <class E>
  E enumeration(std::size_t index) const noexcept {
    return static_cast<E>(static_cast<std::uint8_t>(raw(index)));
  }
  bool flag(std::size_t index) const noexcept { return raw(index) == 1; }
  std::uint8_t counter(std::size_t index) const noexcept {
    return static_cast<std::uint8_t>(raw(index));
  }
  template <class T>
  std::optional<T> integer(std::size_t index) const noexcept {
    const auto v = value(index);
    if (!v) return std::nullopt;
    return static_cast<T>(raw(index));
  }
  template <class E>
  std::optional<E> optional_enumeration(std::size_t index) const noexcept {
    if (decoded_.values[index].status == SignalStatus::not_available) return std::nullopt;
    return enumeration<E>(index);
  }

 private:
  DecodedSignals decoded_;
};

bool is_ours(MessageKind kind, const can_frame& f, const IdScheme& ids) noexcept {
  const auto id = identify(f.can_id, ids);
  return id && id->kind == kind && id->node_id == ids.node_id &&
         has_layout_of(message_spec(kind), f);
}

// `f` (message K) with the identifier of the 29-bit command pair's peer `peer`.
template <MessageKind K>
can_frame with_peer(can_frame f, const IdScheme& ids, std::uint8_t peer) noexcept {
  f.can_id = can_id(K, ids, peer);
  return f;
}

// ---- CompassHeading ---------------------------------------------------------------------------
constexpr auto kHeading = MessageKind::compass_heading;
constexpr std::size_t kHdgHeading = signal_index(kHeading, "Heading");
constexpr std::size_t kHdgPitch = signal_index(kHeading, "Pitch");
constexpr std::size_t kHdgRoll = signal_index(kHeading, "Roll");
constexpr std::size_t kHdgReference = signal_index(kHeading, "HeadingReference");
constexpr std::size_t kHdgCompensated = signal_index(kHeading, "Compensated");
constexpr std::size_t kHdgLevelAssumed = signal_index(kHeading, "LevelAssumed");
constexpr std::size_t kHdgSensorState = signal_index(kHeading, "SensorState");
constexpr std::size_t kHdgCounter = signal_index(kHeading, "Counter");

// ---- CompassField / CompassFieldRaw -----------------------------------------------------------
constexpr auto kField = MessageKind::compass_field;
constexpr std::size_t kFldX = signal_index(kField, "FieldX");
constexpr std::size_t kFldY = signal_index(kField, "FieldY");
constexpr std::size_t kFldZ = signal_index(kField, "FieldZ");
constexpr std::size_t kFldCounter = signal_index(kField, "Counter");
constexpr auto kFieldRaw = MessageKind::compass_field_raw;
constexpr std::size_t kRawX = signal_index(kFieldRaw, "RawFieldX");
constexpr std::size_t kRawY = signal_index(kFieldRaw, "RawFieldY");
constexpr std::size_t kRawZ = signal_index(kFieldRaw, "RawFieldZ");
constexpr std::size_t kRawCounter = signal_index(kFieldRaw, "Counter");

// ---- GatewayCommand / GatewayCommandAck -------------------------------------------------------
constexpr auto kCommand = MessageKind::gateway_command;
constexpr std::size_t kCmdOpcode = signal_index(kCommand, "Opcode");
constexpr std::size_t kCmdSequence = signal_index(kCommand, "Sequence");
constexpr std::size_t kCmdArgument = signal_index(kCommand, "Argument");
constexpr auto kAck = MessageKind::gateway_command_ack;
constexpr std::size_t kAckOpcode = signal_index(kAck, "Opcode");
constexpr std::size_t kAckSequence = signal_index(kAck, "Sequence");
constexpr std::size_t kAckResult = signal_index(kAck, "Result");

// ---- CalibrationStatus / CalibrationResult ----------------------------------------------------
constexpr auto kStatus = MessageKind::calibration_status;
constexpr std::size_t kStaState = signal_index(kStatus, "State");
constexpr std::size_t kStaProgress = signal_index(kStatus, "Progress");
constexpr std::size_t kStaCoverage = signal_index(kStatus, "CoverageDeg");
constexpr std::size_t kStaSamples = signal_index(kStatus, "Samples");
constexpr std::size_t kStaReason = signal_index(kStatus, "Reason");
constexpr auto kResult = MessageKind::calibration_result;
constexpr std::size_t kResAlpha = signal_index(kResult, "Alpha");
constexpr std::size_t kResBeta = signal_index(kResult, "Beta");
constexpr std::size_t kResSigmaAlpha = signal_index(kResult, "SigmaAlpha");
constexpr std::size_t kResSigmaBeta = signal_index(kResult, "SigmaBeta");
constexpr std::size_t kResQuality = signal_index(kResult, "Quality");
constexpr std::size_t kResActive = signal_index(kResult, "Active");

// ---- GatewayHealth ----------------------------------------------------------------------------
constexpr auto kHealth = MessageKind::gateway_health;
constexpr std::size_t kHltUptime = signal_index(kHealth, "Uptime");
constexpr std::size_t kHltSensorState = signal_index(kHealth, "SensorState");
constexpr std::size_t kHltBusState = signal_index(kHealth, "BusState");
constexpr std::size_t kHltCalibrationFile = signal_index(kHealth, "CalibrationFile");
constexpr std::size_t kHltLinesAccepted = signal_index(kHealth, "SerialLinesAccepted");
constexpr std::size_t kHltLinesRejected = signal_index(kHealth, "SerialLinesRejected");
constexpr std::size_t kHltFramesDropped = signal_index(kHealth, "CanFramesDropped");
constexpr std::size_t kHltCommandsRejected = signal_index(kHealth, "CommandsRejected");

// ---- GatewayCounters / GatewayDrops -----------------------------------------------------------
constexpr auto kCounters = MessageKind::gateway_counters;
constexpr std::size_t kCntLinesAccepted = signal_index(kCounters, "SerialLinesAccepted");
constexpr std::size_t kCntLinesRejected = signal_index(kCounters, "SerialLinesRejected");
constexpr auto kDrops = MessageKind::gateway_drops;
constexpr std::size_t kDrpRxKernel = signal_index(kDrops, "CanRxDroppedKernel");
constexpr std::size_t kDrpBudget = signal_index(kDrops, "CommandsDroppedBudget");
constexpr std::size_t kDrpFramesDropped = signal_index(kDrops, "CanFramesDropped");
constexpr std::size_t kDrpCommandsRejected = signal_index(kDrops, "CommandsRejected");

// ---- CompassIntegrity -------------------------------------------------------------------------
constexpr auto kIntegrity = MessageKind::compass_integrity;
constexpr std::size_t kIntPage = signal_index(kIntegrity, "Page");
constexpr std::size_t kIntMountState = signal_index(kIntegrity, "MountState");
constexpr std::size_t kIntMountAlpha = signal_index(kIntegrity, "MountAlpha");
constexpr std::size_t kIntMountBeta = signal_index(kIntegrity, "MountBeta");
constexpr std::size_t kIntMountSigmaAlpha = signal_index(kIntegrity, "MountSigmaAlpha");
constexpr std::size_t kIntMountSigmaBeta = signal_index(kIntegrity, "MountSigmaBeta");
constexpr std::size_t kIntWindowTurning = signal_index(kIntegrity, "WindowTurning");
constexpr std::size_t kIntTiltAlpha = signal_index(kIntegrity, "TiltAlpha");
constexpr std::size_t kIntTiltBeta = signal_index(kIntegrity, "TiltBeta");
constexpr std::size_t kIntTiltSigmaAlpha = signal_index(kIntegrity, "TiltSigmaAlpha");
constexpr std::size_t kIntTiltSigmaBeta = signal_index(kIntegrity, "TiltSigmaBeta");
constexpr std::size_t kIntDisagree = signal_index(kIntegrity, "EstimatesDisagree");
constexpr std::size_t kIntDisturbed = signal_index(kIntegrity, "Disturbed");
constexpr std::size_t kIntMagnitude = signal_index(kIntegrity, "MagnitudeDeviation");
constexpr std::size_t kIntInclination = signal_index(kIntegrity, "InclinationDeviation");
constexpr std::size_t kIntHeadingSigma = signal_index(kIntegrity, "HeadingSigma");
constexpr std::size_t kIntDisturbances = signal_index(kIntegrity, "Disturbances");

FrameBuilder<kIntegrity> integrity_page(IntegrityPage page) noexcept {
  FrameBuilder<kIntegrity> b;
  b.set(kIntPage, as_physical(page));
  return b;
}

// A CompassIntegrity frame of our node carrying `page`.
bool is_integrity_page(const can_frame& f, const IdScheme& ids, IntegrityPage page) noexcept {
  return is_ours(kIntegrity, f, ids) &&
         FrameReader<kIntegrity>(f).raw(kIntPage) == static_cast<std::int64_t>(page);
}

}  // namespace

can_frame encode(const CompassHeadingMsg& m, const IdScheme& ids) noexcept {
  return FrameBuilder<kHeading>()
      .set(kHdgHeading, m.heading_deg)
      .set(kHdgPitch, m.pitch_deg)
      .set(kHdgRoll, m.roll_deg)
      .set(kHdgReference, as_physical(m.reference))
      .set(kHdgCompensated, m.compensated ? 1.0 : 0.0)
      .set(kHdgLevelAssumed, m.level_assumed ? 1.0 : 0.0)
      .set(kHdgSensorState, as_physical(m.sensor_state))
      .set(kHdgCounter, m.counter)
      .build(ids);
}

can_frame encode(const CompassFieldMsg& m, const IdScheme& ids) noexcept {
  return FrameBuilder<kField>()
      .set(kFldX, m.x_body_uT)
      .set(kFldY, m.y_body_uT)
      .set(kFldZ, m.z_body_uT)
      .set(kFldCounter, m.counter)
      .build(ids);
}

can_frame encode(const CompassFieldRawMsg& m, const IdScheme& ids) noexcept {
  return FrameBuilder<kFieldRaw>()
      .set(kRawX, m.x_sensor_uT)
      .set(kRawY, m.y_sensor_uT)
      .set(kRawZ, m.z_sensor_uT)
      .set(kRawCounter, m.counter)
      .build(ids);
}

can_frame encode(const GatewayCommandMsg& m, const IdScheme& ids, std::uint8_t sender) noexcept {
  return with_peer<kCommand>(FrameBuilder<kCommand>()
                                 .set(kCmdOpcode, as_physical(m.opcode))
                                 .set(kCmdSequence, as_physical(m.sequence))
                                 .set(kCmdArgument, as_physical(m.argument))
                                 .build(ids),
                             ids, sender);
}

can_frame encode(const GatewayCommandAckMsg& m, const IdScheme& ids, std::uint8_t to) noexcept {
  return with_peer<kAck>(FrameBuilder<kAck>()
                             .set(kAckOpcode, as_physical(m.opcode))
                             .set(kAckSequence, as_physical(m.sequence))
                             .set(kAckResult, as_physical(m.result))
                             .build(ids),
                         ids, to);
}

can_frame encode(const CalibrationStatusMsg& m, const IdScheme& ids) noexcept {
  return FrameBuilder<kStatus>()
      .set(kStaState, as_physical(m.state))
      .set(kStaProgress, m.progress_pct)
      .set(kStaCoverage, m.coverage_deg)
      .set(kStaSamples, as_physical(m.samples))
      .set(kStaReason, as_physical(m.reason))
      .build(ids);
}

can_frame encode(const CalibrationResultMsg& m, const IdScheme& ids) noexcept {
  return FrameBuilder<kResult>()
      .set(kResAlpha, m.alpha_deg)
      .set(kResBeta, m.beta_deg)
      .set(kResSigmaAlpha, m.sigma_alpha_deg)
      .set(kResSigmaBeta, m.sigma_beta_deg)
      .set(kResQuality, as_physical(m.quality))
      .set(kResActive, m.active ? 1.0 : 0.0)
      .build(ids);
}

can_frame encode(const GatewayHealthMsg& m, const IdScheme& ids) noexcept {
  return FrameBuilder<kHealth>()
      .set(kHltUptime, as_physical(m.uptime_s))
      .set(kHltSensorState, as_physical(m.sensor_state))
      .set(kHltBusState, as_physical(m.bus_state))
      .set(kHltLinesAccepted, as_physical(m.serial_lines_accepted))
      .set(kHltLinesRejected, as_physical(m.serial_lines_rejected))
      .set(kHltFramesDropped, as_physical(m.can_frames_dropped))
      .set(kHltCommandsRejected, as_physical(m.commands_rejected))
      .set(kHltCalibrationFile, as_physical(m.calibration_file))
      .build(ids);
}

can_frame encode(const GatewayCountersMsg& m, const IdScheme& ids) noexcept {
  return FrameBuilder<kCounters>()
      .set(kCntLinesAccepted, m.serial_lines_accepted)
      .set(kCntLinesRejected, m.serial_lines_rejected)
      .build(ids);
}

can_frame encode(const GatewayDropsMsg& m, const IdScheme& ids) noexcept {
  return FrameBuilder<kDrops>()
      .set(kDrpRxKernel, m.can_rx_dropped_kernel)
      .set(kDrpBudget, m.commands_dropped_budget)
      .set(kDrpFramesDropped, m.can_frames_dropped)
      .set(kDrpCommandsRejected, m.commands_rejected)
      .build(ids);
}

template <>
std::optional<CompassHeadingMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kHeading, f, ids)) return std::nullopt;
  const FrameReader<kHeading> r(f);
  return CompassHeadingMsg{.heading_deg = r.value(kHdgHeading),
                           .pitch_deg = r.value(kHdgPitch),
                           .roll_deg = r.value(kHdgRoll),
                           .reference = r.enumeration<HeadingReference>(kHdgReference),
                           .compensated = r.flag(kHdgCompensated),
                           .sensor_state = r.enumeration<SensorState>(kHdgSensorState),
                           .counter = r.counter(kHdgCounter),
                           .level_assumed = r.flag(kHdgLevelAssumed)};
}

template <>
std::optional<CompassFieldMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kField, f, ids)) return std::nullopt;
  const FrameReader<kField> r(f);
  return CompassFieldMsg{.x_body_uT = r.value(kFldX),
                         .y_body_uT = r.value(kFldY),
                         .z_body_uT = r.value(kFldZ),
                         .counter = r.counter(kFldCounter)};
}

template <>
std::optional<CompassFieldRawMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kFieldRaw, f, ids)) return std::nullopt;
  const FrameReader<kFieldRaw> r(f);
  return CompassFieldRawMsg{.x_sensor_uT = r.value(kRawX),
                            .y_sensor_uT = r.value(kRawY),
                            .z_sensor_uT = r.value(kRawZ),
                            .counter = r.counter(kRawCounter)};
}

template <>
std::optional<GatewayCommandMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  const CommandDecode d = decode_gateway_command(f, ids);
  if (d.status != CommandFrameStatus::ok) return std::nullopt;
  return d.command;
}

template <>
std::optional<GatewayCommandAckMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kAck, f, ids)) return std::nullopt;
  const FrameReader<kAck> r(f);
  return GatewayCommandAckMsg{.opcode = r.optional_enumeration<Opcode>(kAckOpcode),
                              .sequence = r.integer<std::uint8_t>(kAckSequence),
                              .result = r.enumeration<CommandResult>(kAckResult)};
}

template <>
std::optional<CalibrationStatusMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kStatus, f, ids)) return std::nullopt;
  const FrameReader<kStatus> r(f);
  return CalibrationStatusMsg{.state = r.enumeration<CalibrationState>(kStaState),
                              .progress_pct = r.value(kStaProgress),
                              .coverage_deg = r.value(kStaCoverage),
                              .samples = r.integer<std::uint32_t>(kStaSamples),
                              .reason = r.enumeration<Reason>(kStaReason)};
}

template <>
std::optional<CalibrationResultMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kResult, f, ids)) return std::nullopt;
  const FrameReader<kResult> r(f);
  return CalibrationResultMsg{.alpha_deg = r.value(kResAlpha),
                              .beta_deg = r.value(kResBeta),
                              .sigma_alpha_deg = r.value(kResSigmaAlpha),
                              .sigma_beta_deg = r.value(kResSigmaBeta),
                              .quality = r.optional_enumeration<Quality>(kResQuality),
                              .active = r.flag(kResActive)};
}

template <>
std::optional<GatewayHealthMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kHealth, f, ids)) return std::nullopt;
  const FrameReader<kHealth> r(f);
  return GatewayHealthMsg{
      .uptime_s = r.integer<std::uint32_t>(kHltUptime),
      .sensor_state = r.enumeration<SensorState>(kHltSensorState),
      .bus_state = r.enumeration<BusState>(kHltBusState),
      .serial_lines_accepted = r.integer<std::uint32_t>(kHltLinesAccepted),
      .serial_lines_rejected = r.integer<std::uint32_t>(kHltLinesRejected),
      .can_frames_dropped = r.integer<std::uint32_t>(kHltFramesDropped),
      .commands_rejected = r.integer<std::uint32_t>(kHltCommandsRejected),
      .calibration_file = r.enumeration<CalibrationFileState>(kHltCalibrationFile)};
}

template <>
std::optional<GatewayCountersMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kCounters, f, ids)) return std::nullopt;
  const FrameReader<kCounters> r(f);
  return GatewayCountersMsg{
      .serial_lines_accepted = static_cast<std::uint32_t>(r.raw(kCntLinesAccepted)),
      .serial_lines_rejected = static_cast<std::uint32_t>(r.raw(kCntLinesRejected))};
}

template <>
std::optional<GatewayDropsMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_ours(kDrops, f, ids)) return std::nullopt;
  const FrameReader<kDrops> r(f);
  return GatewayDropsMsg{
      .can_rx_dropped_kernel = static_cast<std::uint16_t>(r.raw(kDrpRxKernel)),
      .commands_dropped_budget = static_cast<std::uint16_t>(r.raw(kDrpBudget)),
      .can_frames_dropped = static_cast<std::uint16_t>(r.raw(kDrpFramesDropped)),
      .commands_rejected = static_cast<std::uint16_t>(r.raw(kDrpCommandsRejected))};
}

can_frame encode(const CompassIntegrityMountMsg& m, const IdScheme& ids) noexcept {
  return integrity_page(IntegrityPage::mount)
      .set(kIntMountState, as_physical(m.state))
      .set(kIntMountAlpha, m.alpha_deg)
      .set(kIntMountBeta, m.beta_deg)
      .set(kIntMountSigmaAlpha, m.sigma_alpha_deg)
      .set(kIntMountSigmaBeta, m.sigma_beta_deg)
      .set(kIntWindowTurning, m.window_turning_deg)
      .build(ids);
}

can_frame encode(const CompassIntegrityTiltMsg& m, const IdScheme& ids) noexcept {
  return integrity_page(IntegrityPage::tilt)
      .set(kIntTiltAlpha, m.alpha_deg)
      .set(kIntTiltBeta, m.beta_deg)
      .set(kIntTiltSigmaAlpha, m.sigma_alpha_deg)
      .set(kIntTiltSigmaBeta, m.sigma_beta_deg)
      .set(kIntDisagree, m.estimates_disagree ? 1.0 : 0.0)
      .build(ids);
}

can_frame encode(const CompassIntegrityDisturbanceMsg& m, const IdScheme& ids) noexcept {
  return integrity_page(IntegrityPage::disturbance)
      .set(kIntDisturbed, m.disturbed ? 1.0 : 0.0)
      .set(kIntMagnitude, m.magnitude_deviation_uT)
      .set(kIntInclination, m.inclination_deviation_deg)
      .set(kIntHeadingSigma, m.heading_sigma_deg)
      .set(kIntDisturbances, as_physical(m.disturbances))
      .build(ids);
}

template <>
std::optional<CompassIntegrityMountMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_integrity_page(f, ids, IntegrityPage::mount)) return std::nullopt;
  const FrameReader<kIntegrity> r(f);
  return CompassIntegrityMountMsg{.state = r.enumeration<MountState>(kIntMountState),
                                  .alpha_deg = r.value(kIntMountAlpha),
                                  .beta_deg = r.value(kIntMountBeta),
                                  .sigma_alpha_deg = r.value(kIntMountSigmaAlpha),
                                  .sigma_beta_deg = r.value(kIntMountSigmaBeta),
                                  .window_turning_deg = r.value(kIntWindowTurning)};
}

template <>
std::optional<CompassIntegrityTiltMsg> decode(const can_frame& f, const IdScheme& ids) noexcept {
  if (!is_integrity_page(f, ids, IntegrityPage::tilt)) return std::nullopt;
  const FrameReader<kIntegrity> r(f);
  return CompassIntegrityTiltMsg{.alpha_deg = r.value(kIntTiltAlpha),
                                 .beta_deg = r.value(kIntTiltBeta),
                                 .sigma_alpha_deg = r.value(kIntTiltSigmaAlpha),
                                 .sigma_beta_deg = r.value(kIntTiltSigmaBeta),
                                 .estimates_disagree = r.flag(kIntDisagree)};
}

template <>
std::optional<CompassIntegrityDisturbanceMsg> decode(const can_frame& f,
                                                     const IdScheme& ids) noexcept {
  if (!is_integrity_page(f, ids, IntegrityPage::disturbance)) return std::nullopt;
  const FrameReader<kIntegrity> r(f);
  return CompassIntegrityDisturbanceMsg{.disturbed = r.flag(kIntDisturbed),
                                        .magnitude_deviation_uT = r.value(kIntMagnitude),
                                        .inclination_deviation_deg = r.value(kIntInclination),
                                        .heading_sigma_deg = r.value(kIntHeadingSigma),
                                        .disturbances = r.integer<std::uint32_t>(kIntDisturbances)};
}

CommandDecode decode_gateway_command(const can_frame& f, const IdScheme& ids) noexcept {
  CommandDecode out;
  if ((f.can_id & CAN_ERR_FLAG) != 0) return out;
  const bool remote = (f.can_id & CAN_RTR_FLAG) != 0;
  const auto id = identify(f.can_id & ~CAN_RTR_FLAG, ids);
  if (!id || id->kind != kCommand || id->node_id != ids.node_id) return out;
  out.sender = id->peer;
  if (remote) {
    out.status = CommandFrameStatus::remote_frame;
    return out;
  }

  // Read whatever the frame carries, so that even a short frame's ack can echo it.
  const MessageSpec& spec = message_spec(kCommand);
  const std::uint64_t payload = payload_of(f);
  const auto field = [&](std::size_t index) {
    const SignalSpec& s = spec.signals[index];
    const bool present = f.len * 8u >= static_cast<unsigned>(s.start_bit + s.length);
    return present ? interpret(s, extract_raw(payload, s)) : SignalValue{};
  };
  const SignalValue opcode = field(kCmdOpcode);
  const SignalValue sequence = field(kCmdSequence);
  const SignalValue argument = field(kCmdArgument);
  if (opcode.status != SignalStatus::not_available) {
    out.command.opcode = static_cast<Opcode>(static_cast<std::uint8_t>(opcode.raw));
  }
  if (sequence.status == SignalStatus::valid) {
    out.command.sequence = static_cast<std::uint8_t>(sequence.raw);
  }
  if (argument.status == SignalStatus::valid) {
    out.command.argument = static_cast<std::int32_t>(argument.raw);
  }

  if (f.len != spec.dlc) {
    out.status = CommandFrameStatus::wrong_length;
  } else if (!out.command.sequence) {
    out.status = CommandFrameStatus::sequence_not_available;
  } else {
    out.status = CommandFrameStatus::ok;
  }
  return out;
}

bool is_known(Opcode op) noexcept {
  return !wire_name(op).empty();
}

}  // namespace cgw::can
