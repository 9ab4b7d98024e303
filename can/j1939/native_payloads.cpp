#include "can/j1939/native_payloads.hpp"

#include <linux/can.h>

#include "can/id_scheme.hpp"
#include "can/message_catalog.hpp"

namespace cgw::can::j1939 {
namespace {

// The native codec works on frames; any scheme will do, the payload does not depend on it (the
// 29-bit command pair of node 0 with the default tool address decodes as the pair of node 0).
constexpr IdScheme kScheme = default_scheme(true, 0);

std::array<std::uint8_t, 8> data_of(const can_frame& f) noexcept {
  std::array<std::uint8_t, 8> out{};
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = f.data[i];
  return out;
}

// The native frame of `kind` carrying `payload` (at most 8 bytes; len = the payload's length).
can_frame frame_of(MessageKind kind, std::span<const std::uint8_t> payload) noexcept {
  can_frame f{};
  f.can_id = can_id(kind, kScheme);
  const std::size_t n = payload.size() < CAN_MAX_DLEN ? payload.size() : CAN_MAX_DLEN;
  f.len = static_cast<__u8>(n);
  for (std::size_t i = 0; i < n; ++i)
    f.data[i] = payload[i];
  return f;
}

template <class M>
std::optional<M> decode_as(MessageKind kind, std::span<const std::uint8_t> payload) noexcept {
  if (payload.size() != message_spec(kind).dlc) return std::nullopt;
  return decode<M>(frame_of(kind, payload), kScheme);
}

}  // namespace

std::array<std::uint8_t, 8> native_payload(const CompassHeadingMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const CompassFieldMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const CompassFieldRawMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const CalibrationStatusMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const CalibrationResultMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const GatewayHealthMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const GatewayCountersMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const GatewayDropsMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const GatewayCommandAckMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const GatewayCommandMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const CompassIntegrityMountMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const CompassIntegrityTiltMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}
std::array<std::uint8_t, 8> native_payload(const CompassIntegrityDisturbanceMsg& m) noexcept {
  return data_of(encode(m, kScheme));
}

template <>
std::optional<CompassHeadingMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<CompassHeadingMsg>(MessageKind::compass_heading, p);
}
template <>
std::optional<CompassFieldMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<CompassFieldMsg>(MessageKind::compass_field, p);
}
template <>
std::optional<CompassFieldRawMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<CompassFieldRawMsg>(MessageKind::compass_field_raw, p);
}
template <>
std::optional<CalibrationStatusMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<CalibrationStatusMsg>(MessageKind::calibration_status, p);
}
template <>
std::optional<CalibrationResultMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<CalibrationResultMsg>(MessageKind::calibration_result, p);
}
template <>
std::optional<GatewayHealthMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<GatewayHealthMsg>(MessageKind::gateway_health, p);
}
template <>
std::optional<GatewayCountersMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<GatewayCountersMsg>(MessageKind::gateway_counters, p);
}
template <>
std::optional<GatewayDropsMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<GatewayDropsMsg>(MessageKind::gateway_drops, p);
}
template <>
std::optional<CompassIntegrityMountMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<CompassIntegrityMountMsg>(MessageKind::compass_integrity, p);
}
template <>
std::optional<CompassIntegrityTiltMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<CompassIntegrityTiltMsg>(MessageKind::compass_integrity, p);
}
template <>
std::optional<CompassIntegrityDisturbanceMsg> decode_native(
    std::span<const std::uint8_t> p) noexcept {
  return decode_as<CompassIntegrityDisturbanceMsg>(MessageKind::compass_integrity, p);
}
template <>
std::optional<GatewayCommandAckMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  return decode_as<GatewayCommandAckMsg>(MessageKind::gateway_command_ack, p);
}
template <>
std::optional<GatewayCommandMsg> decode_native(std::span<const std::uint8_t> p) noexcept {
  const CommandDecode d = decode_native_command(p);
  if (d.status != CommandFrameStatus::ok) return std::nullopt;
  return d.command;
}

CommandDecode decode_native_command(std::span<const std::uint8_t> payload) noexcept {
  // The native decoder reads what the first (up to 8) bytes carry and judges the length.
  CommandDecode d =
      decode_gateway_command(frame_of(MessageKind::gateway_command, payload), kScheme);
  if (payload.size() != message_spec(MessageKind::gateway_command).dlc) {
    d.status = CommandFrameStatus::wrong_length;
  }
  return d;
}

}  // namespace cgw::can::j1939
