// The generic codec of the J1939 catalog (can/j1939/j1939_catalog.hpp), payload-level because
// the kernel's J1939 stack carries payloads, not frames: packs and unpacks any catalog message
// signal by signal (physical values in the signal's unit, nullopt <-> the not-available raw
// value, the out-of-range rules of can/signal_codec.hpp), classifies raw values by J1939-71's
// ranges, tells which catalog message a PGN and addresses are, and gives the identifiers of the
// profile's DBC. The typed codecs and compass-decode are built on it. Pure and noexcept.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "can/j1939/j1939_catalog.hpp"
#include "can/j1939/j1939_id.hpp"
#include "can/signal_codec.hpp"

namespace cgw::can::j1939 {

using Payload = std::array<std::uint8_t, kJ1939Dlc>;

// J1939-71's classes of a raw parameter value. Parameters of whole bytes (8, 16, 24, 32 bits):
// by the most significant byte, 0x00..0xFA valid, 0xFB..0xFD reserved, 0xFE error, 0xFF not
// available. 2-bit states: 0, 1 valid, 2 error, 3 not available. Other lengths: all ones not
// available, anything else valid.
enum class ParameterRange : std::uint8_t { valid, reserved, error, not_available };
ParameterRange parameter_range(std::uint8_t length_bits, std::uint64_t raw) noexcept;

// A signal's value: as can::interpret(), and for a numeric parameter with an SPN the whole
// not-available range (e.g. 0xFF00..0xFFFF) reads as not_available; error and reserved raw
// values stay out_of_range (tell them apart with parameter_range).
SignalValue interpret_parameter(const SignalSpec& s, std::uint32_t spn, std::int64_t raw) noexcept;

// True when signal `index` of `m` follows J1939-71's numeric ranges (an SPN, not an enumeration).
bool is_numeric_parameter(const J1939MessageSpec& m, std::size_t index) noexcept;

// The 8 data bytes of `m` from raw values in catalog order (missing trailing values are
// not-available; unused bits are 1s).
Payload encode_raw(const J1939MessageSpec& m, std::span<const std::int64_t> raw) noexcept;

// ... and from physical values (nullopt = not available).
Payload encode_physical(const J1939MessageSpec& m,
                        std::span<const std::optional<double>> physical) noexcept;

// Every signal of `m` from `payload` (bits beyond the payload read as 1s), in catalog order.
DecodedSignals decode_signals(const J1939MessageSpec& m,
                              std::span<const std::uint8_t> payload) noexcept;

// The payload lengths `m` is decoded from: native messages exactly 8 bytes (as on the native
// bus); standard PGNs 8 or more (a later revision may append parameters; the known ones are read).
bool accepts_length(const J1939MessageSpec& m, std::size_t size) noexcept;

// The catalog message a PGN with these addresses is, or nullptr (lengths are not checked):
// standard PGNs from any source; the Proprietary B native messages only from `gateway_address`
// (they carry no manufacturer header, so the same PGN from another node is another maker's);
// 61184 is GatewayCommand when addressed to `gateway_address`, GatewayCommandAck when sent by it.
const J1939MessageSpec* identify(const J1939Id& id, std::uint8_t gateway_address) noexcept;

// The identifier of `m` between the gateway and the tool at these addresses, at m's priority.
J1939Id id_for(const J1939MessageSpec& m, std::uint8_t gateway_address,
               std::uint8_t tool_address) noexcept;

// The J1939 catalog entry carrying native message `kind`.
const J1939MessageSpec& spec_for_native(MessageKind kind) noexcept;

}  // namespace cgw::can::j1939
