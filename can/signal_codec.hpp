// The generic codec: packs and unpacks any catalog message signal by signal, physical values in
// the signal's unit (can/message_catalog.hpp), std::nullopt <-> the not-available raw value. The
// typed messages (can/messages.hpp) and the decoder tool are built on it. Pure and noexcept.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include <linux/can.h>

#include "can/id_scheme.hpp"
#include "can/signal_spec.hpp"

namespace cgw::can {

// The raw values a signal may carry as valid data (the not-available value lies outside).
struct RawRange {
  std::int64_t min;
  std::int64_t max;
};
RawRange valid_raw_range(const SignalSpec& s) noexcept;

// The raw value sent for a missing value: s.not_available_raw, or the minimum for a signal that
// has no not-available value (s.has_not_available false: a cumulative counter).
std::int64_t missing_raw(const SignalSpec& s) noexcept;

// The raw value to send for `physical`: nullopt, NaN/inf and (per s.out_of_range) values outside
// [minimum, maximum] give missing_raw(s); otherwise the nearest raw step.
std::int64_t to_raw(const SignalSpec& s, std::optional<double> physical) noexcept;

enum class SignalStatus : std::uint8_t {
  valid,
  not_available,
  out_of_range,  // neither valid nor the not-available value: a sender bug, never a number
  absent,        // a page signal of a multiplexed message that this frame's page does not carry
};

struct SignalValue {
  SignalStatus status = SignalStatus::not_available;
  std::int64_t raw = 0;
  double physical = 0.0;  // offset + raw * scale; meaningful only when valid

  // The physical value when valid, else nullopt.
  std::optional<double> value() const noexcept {
    return status == SignalStatus::valid ? std::optional<double>(physical) : std::nullopt;
  }
};
SignalValue interpret(const SignalSpec& s, std::int64_t raw) noexcept;

// Bit access on the 64-bit little-endian payload (byte 0 = bits 0..7).
std::uint64_t payload_of(const can_frame& f) noexcept;
std::int64_t extract_raw(std::uint64_t payload, const SignalSpec& s) noexcept;  // sign-extended
std::uint64_t insert_raw(std::uint64_t payload, const SignalSpec& s, std::int64_t raw) noexcept;

// A whole message from raw values in catalog signal order (missing trailing values are
// missing_raw; unused bits are 1s). In a multiplexed message only the signals of the page that
// raw[multiplexor] names are written; the others' bits stay 1s. The ID is can_id(m.kind, ids): the
// 29-bit command pair between the node and kDefaultToolAddress (can/id_scheme.hpp).
can_frame encode_raw(const MessageSpec& m, const IdScheme& ids,
                     std::span<const std::int64_t> raw) noexcept;

// ... and from physical values (nullopt = not available).
can_frame encode_physical(const MessageSpec& m, const IdScheme& ids,
                          std::span<const std::optional<double>> physical) noexcept;

// Every signal of `m` from `f`'s payload, in catalog order; the page signals a multiplexed
// frame does not carry are `absent`. The caller checks ID and DLC first (see has_layout_of).
struct DecodedSignals {
  std::array<SignalValue, kMaxSignalsPerMessage> values{};
  std::size_t count = 0;
  std::span<const SignalValue> view() const noexcept { return {values.data(), count}; }
};
DecodedSignals decode_signals(const MessageSpec& m, const can_frame& f) noexcept;

// True when `f` is a data frame (not remote, not error) with exactly m.dlc bytes.
bool has_layout_of(const MessageSpec& m, const can_frame& f) noexcept;

}  // namespace cgw::can
