// The gateway's native messages (can/messages.hpp) as J1939 payloads: on a J1939 network they
// travel with no header, 8 bytes laid out exactly as the native frames' data (Proprietary B PGNs
// 0xFF40.. broadcast, Proprietary A 61184 addressed; can/j1939/j1939_catalog.hpp). Encoding and
// decoding go through the native typed codec and catalog, so the two protocols cannot disagree.
// Units, not-available values and out-of-range rules are the native ones (docs/can-protocol.md).
// Pure and noexcept.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "can/messages.hpp"

namespace cgw::can::j1939 {

std::array<std::uint8_t, 8> native_payload(const CompassHeadingMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const CompassFieldMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const CompassFieldRawMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const CalibrationStatusMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const CalibrationResultMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const GatewayHealthMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const GatewayCountersMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const GatewayDropsMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const GatewayCommandAckMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const GatewayCommandMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const CompassIntegrityMountMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const CompassIntegrityTiltMsg& m) noexcept;
std::array<std::uint8_t, 8> native_payload(const CompassIntegrityDisturbanceMsg& m) noexcept;

// A native message from a payload: nullopt unless it has exactly 8 bytes (for GatewayCommandMsg:
// unless decode_native_command says ok).
template <class M>
std::optional<M> decode_native(std::span<const std::uint8_t> payload) noexcept;

template <>
std::optional<CompassHeadingMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<CompassFieldMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<CompassFieldRawMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<CalibrationStatusMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<CalibrationResultMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<GatewayHealthMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<GatewayCountersMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<GatewayDropsMsg> decode_native(std::span<const std::uint8_t>) noexcept;
// The CompassIntegrity pages: nullopt also for a payload of another page.
template <>
std::optional<CompassIntegrityMountMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<CompassIntegrityTiltMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<CompassIntegrityDisturbanceMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<GatewayCommandAckMsg> decode_native(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<GatewayCommandMsg> decode_native(std::span<const std::uint8_t>) noexcept;

// The gateway's view of a GatewayCommand payload (61184 addressed to it; the caller has routed
// it by PGN and destination): as can::decode_gateway_command, with status ok,
// wrong_length (any length but 8: answered Malformed, echoing what the first bytes carried) or
// sequence_not_available (Sequence 255: Malformed). Never not_a_command or remote_frame.
CommandDecode decode_native_command(std::span<const std::uint8_t> payload) noexcept;

}  // namespace cgw::can::j1939
