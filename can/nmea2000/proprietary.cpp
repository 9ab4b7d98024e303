#include "can/nmea2000/proprietary.hpp"

#include "can/nmea2000/n2k_frame_builder.hpp"

namespace cgw::can::n2k {
namespace {

using detail::as_physical;
using detail::FrameBuilder;
using detail::FrameReader;

constexpr auto kCmd = N2kMessageKind::calibration_command;
constexpr std::size_t kCmdOpcode = n2k_signal_index(kCmd, "Opcode");
constexpr std::size_t kCmdSequence = n2k_signal_index(kCmd, "Sequence");
constexpr std::size_t kCmdArgument = n2k_signal_index(kCmd, "Argument");

constexpr auto kAck = N2kMessageKind::calibration_command_ack;
constexpr std::size_t kAckOpcode = n2k_signal_index(kAck, "Opcode");
constexpr std::size_t kAckSequence = n2k_signal_index(kAck, "Sequence");
constexpr std::size_t kAckResult = n2k_signal_index(kAck, "Result");

constexpr auto kStatus = N2kMessageKind::calibration_status;
constexpr std::size_t kStaState = n2k_signal_index(kStatus, "State");
constexpr std::size_t kStaProgress = n2k_signal_index(kStatus, "Progress");
constexpr std::size_t kStaCoverage = n2k_signal_index(kStatus, "CoverageDeg");
constexpr std::size_t kStaSamples = n2k_signal_index(kStatus, "Samples");
constexpr std::size_t kStaReason = n2k_signal_index(kStatus, "Reason");

constexpr auto kResult = N2kMessageKind::calibration_result;
constexpr std::size_t kResAlpha = n2k_signal_index(kResult, "Alpha");
constexpr std::size_t kResBeta = n2k_signal_index(kResult, "Beta");
constexpr std::size_t kResQuality = n2k_signal_index(kResult, "Quality");
constexpr std::size_t kResActive = n2k_signal_index(kResult, "Active");

constexpr auto kSigma = N2kMessageKind::calibration_result_sigma;
constexpr std::size_t kSigSigmaAlpha = n2k_signal_index(kSigma, "SigmaAlpha");
constexpr std::size_t kSigSigmaBeta = n2k_signal_index(kSigma, "SigmaBeta");
constexpr std::size_t kSigQuality = n2k_signal_index(kSigma, "Quality");
constexpr std::size_t kSigActive = n2k_signal_index(kSigma, "Active");

constexpr auto kField = N2kMessageKind::compass_field;
constexpr std::size_t kFldX = n2k_signal_index(kField, "FieldX");
constexpr std::size_t kFldY = n2k_signal_index(kField, "FieldY");
constexpr std::size_t kFldZ = n2k_signal_index(kField, "FieldZ");

constexpr auto kFieldRaw = N2kMessageKind::compass_field_raw;
constexpr std::size_t kRawX = n2k_signal_index(kFieldRaw, "RawFieldX");
constexpr std::size_t kRawY = n2k_signal_index(kFieldRaw, "RawFieldY");
constexpr std::size_t kRawZ = n2k_signal_index(kFieldRaw, "RawFieldZ");

// The identifier of `f` when it is message `kind` with our header, else nullopt.
std::optional<N2kId> ours(N2kMessageKind kind, const can_frame& f,
                          std::uint16_t manufacturer_code) noexcept {
  if (!is_message(n2k_message_spec(kind), f, manufacturer_code)) return std::nullopt;
  return parse_can_id(f.can_id);
}

}  // namespace

can_frame encode(const GatewayCommandMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code) noexcept {
  return FrameBuilder<kCmd>()
      .set(kCmdOpcode, as_physical(m.opcode))
      .set(kCmdSequence, as_physical(m.sequence))
      .set(kCmdArgument, as_physical(m.argument))
      .build(r, manufacturer_code);
}

can_frame encode(const GatewayCommandAckMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code) noexcept {
  return FrameBuilder<kAck>()
      .set(kAckOpcode, as_physical(m.opcode))
      .set(kAckSequence, as_physical(m.sequence))
      .set(kAckResult, as_physical(m.result))
      .build(r, manufacturer_code);
}

can_frame encode(const CalibrationStatusMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code) noexcept {
  return FrameBuilder<kStatus>()
      .set(kStaState, as_physical(m.state))
      .set(kStaProgress, m.progress_pct)
      .set(kStaCoverage, m.coverage_deg)
      .set(kStaSamples, as_physical(m.samples))
      .set(kStaReason, as_physical(m.reason))
      .build(r, manufacturer_code);
}

std::array<can_frame, 2> encode(const CalibrationResultMsg& m, const N2kRoute& r,
                                std::uint16_t manufacturer_code) noexcept {
  const double active = m.active ? 1.0 : 0.0;
  return {FrameBuilder<kResult>()
              .set(kResAlpha, m.alpha_deg)
              .set(kResBeta, m.beta_deg)
              .set(kResQuality, as_physical(m.quality))
              .set(kResActive, active)
              .build(r, manufacturer_code),
          FrameBuilder<kSigma>()
              .set(kSigSigmaAlpha, m.sigma_alpha_deg)
              .set(kSigSigmaBeta, m.sigma_beta_deg)
              .set(kSigQuality, as_physical(m.quality))
              .set(kSigActive, active)
              .build(r, manufacturer_code)};
}

can_frame encode(const CompassFieldMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code) noexcept {
  return FrameBuilder<kField>()
      .set(kFldX, m.x_body_uT)
      .set(kFldY, m.y_body_uT)
      .set(kFldZ, m.z_body_uT)
      .build(r, manufacturer_code);
}

can_frame encode(const CompassFieldRawMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code) noexcept {
  return FrameBuilder<kFieldRaw>()
      .set(kRawX, m.x_sensor_uT)
      .set(kRawY, m.y_sensor_uT)
      .set(kRawZ, m.z_sensor_uT)
      .build(r, manufacturer_code);
}

template <>
std::optional<Received<GatewayCommandMsg>> decode_proprietary(
    const can_frame& f, std::uint16_t manufacturer_code) noexcept {
  const auto id = ours(kCmd, f, manufacturer_code);
  if (!id) return std::nullopt;
  const N2kCommandDecode d = decode_calibration_command(f, id->destination, manufacturer_code);
  if (d.decode.status != CommandFrameStatus::ok) return std::nullopt;
  return Received<GatewayCommandMsg>{*id, d.decode.command};
}

template <>
std::optional<Received<GatewayCommandAckMsg>> decode_proprietary(
    const can_frame& f, std::uint16_t manufacturer_code) noexcept {
  const auto id = ours(kAck, f, manufacturer_code);
  if (!id) return std::nullopt;
  const FrameReader<kAck> r(payload_of_frame(f));
  return Received<GatewayCommandAckMsg>{
      *id, GatewayCommandAckMsg{.opcode = r.optional_enumeration<Opcode>(kAckOpcode),
                                .sequence = r.integer<std::uint8_t>(kAckSequence),
                                .result = r.enumeration<CommandResult>(kAckResult)}};
}

template <>
std::optional<Received<CalibrationStatusMsg>> decode_proprietary(
    const can_frame& f, std::uint16_t manufacturer_code) noexcept {
  const auto id = ours(kStatus, f, manufacturer_code);
  if (!id) return std::nullopt;
  const FrameReader<kStatus> r(payload_of_frame(f));
  return Received<CalibrationStatusMsg>{
      *id, CalibrationStatusMsg{.state = r.enumeration<CalibrationState>(kStaState),
                                .progress_pct = r.value(kStaProgress),
                                .coverage_deg = r.value(kStaCoverage),
                                .samples = r.integer<std::uint32_t>(kStaSamples),
                                .reason = r.enumeration<Reason>(kStaReason)}};
}

template <>
std::optional<Received<CompassFieldMsg>> decode_proprietary(
    const can_frame& f, std::uint16_t manufacturer_code) noexcept {
  const auto id = ours(kField, f, manufacturer_code);
  if (!id) return std::nullopt;
  const FrameReader<kField> r(payload_of_frame(f));
  return Received<CompassFieldMsg>{*id, CompassFieldMsg{.x_body_uT = r.value(kFldX),
                                                        .y_body_uT = r.value(kFldY),
                                                        .z_body_uT = r.value(kFldZ),
                                                        .counter = 0}};
}

template <>
std::optional<Received<CompassFieldRawMsg>> decode_proprietary(
    const can_frame& f, std::uint16_t manufacturer_code) noexcept {
  const auto id = ours(kFieldRaw, f, manufacturer_code);
  if (!id) return std::nullopt;
  const FrameReader<kFieldRaw> r(payload_of_frame(f));
  return Received<CompassFieldRawMsg>{*id, CompassFieldRawMsg{.x_sensor_uT = r.value(kRawX),
                                                              .y_sensor_uT = r.value(kRawY),
                                                              .z_sensor_uT = r.value(kRawZ),
                                                              .counter = 0}};
}

std::optional<Received<CalibrationResultMsg>> decode_calibration_result(
    const can_frame& f, std::uint16_t manufacturer_code) noexcept {
  const auto id = ours(kResult, f, manufacturer_code);
  if (!id) return std::nullopt;
  const FrameReader<kResult> r(payload_of_frame(f));
  return Received<CalibrationResultMsg>{
      *id, CalibrationResultMsg{.alpha_deg = r.value(kResAlpha),
                                .beta_deg = r.value(kResBeta),
                                .sigma_alpha_deg = std::nullopt,
                                .sigma_beta_deg = std::nullopt,
                                .quality = r.optional_enumeration<Quality>(kResQuality),
                                .active = r.flag(kResActive)}};
}

std::optional<Received<CalibrationResultMsg>> decode_calibration_result_sigma(
    const can_frame& f, std::uint16_t manufacturer_code) noexcept {
  const auto id = ours(kSigma, f, manufacturer_code);
  if (!id) return std::nullopt;
  const FrameReader<kSigma> r(payload_of_frame(f));
  return Received<CalibrationResultMsg>{
      *id, CalibrationResultMsg{.alpha_deg = std::nullopt,
                                .beta_deg = std::nullopt,
                                .sigma_alpha_deg = r.value(kSigSigmaAlpha),
                                .sigma_beta_deg = r.value(kSigSigmaBeta),
                                .quality = r.optional_enumeration<Quality>(kSigQuality),
                                .active = r.flag(kSigActive)}};
}

N2kCommandDecode decode_calibration_command(const can_frame& f, std::uint8_t gateway_address,
                                            std::uint16_t manufacturer_code) noexcept {
  N2kCommandDecode out;
  if ((f.can_id & CAN_ERR_FLAG) != 0) return out;
  const bool remote = (f.can_id & CAN_RTR_FLAG) != 0;
  const auto id = parse_can_id(f.can_id & ~CAN_RTR_FLAG);
  if (!id || id->pgn != kPgnProprietaryAddressed || id->destination != gateway_address) return out;
  if (remote) {
    out.id = *id;
    out.decode.status = CommandFrameStatus::remote_frame;
    return out;
  }
  const std::span<const std::uint8_t> payload = payload_of_frame(f);
  const auto header = read_proprietary_header(payload);
  if (!header || header->manufacturer_code != manufacturer_code ||
      header->industry_code != kIndustryMarine) {
    return out;
  }
  out.id = *id;

  // Read whatever the frame carries, so that even a short frame's ack can echo it.
  const N2kMessageSpec& spec = n2k_message_spec(kCmd);
  const DecodedSignals d = decode_signals(spec, payload);
  const auto field = [&](std::size_t index) {
    const SignalSpec& s = spec.signals[index];
    const bool present = payload.size() * 8u >= static_cast<unsigned>(s.start_bit + s.length);
    return present ? d.values[index] : SignalValue{};
  };
  const SignalValue opcode = field(kCmdOpcode);
  const SignalValue sequence = field(kCmdSequence);
  const SignalValue argument = field(kCmdArgument);
  if (opcode.status != SignalStatus::not_available) {
    out.decode.command.opcode = static_cast<Opcode>(static_cast<std::uint8_t>(opcode.raw));
  }
  if (sequence.status == SignalStatus::valid) {
    out.decode.command.sequence = static_cast<std::uint8_t>(sequence.raw);
  }
  if (argument.status == SignalStatus::valid) {
    out.decode.command.argument = static_cast<std::int32_t>(argument.raw);
  }

  if (f.len != spec.dlc) {
    out.decode.status = CommandFrameStatus::wrong_length;
  } else if (!out.decode.command.sequence) {
    out.decode.status = CommandFrameStatus::sequence_not_available;
  } else {
    out.decode.status = CommandFrameStatus::ok;
  }
  return out;
}

}  // namespace cgw::can::n2k
