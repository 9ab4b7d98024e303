// The description of one message and its signals, as the message catalog (can/message_catalog.hpp)
// holds them: everything the codec and the DBC writer need, so both are generated from one place.
// Layout rules of the native protocol: classic CAN, 8-byte frames, little-endian (Intel, DBC @1)
// signals whose start bit is the least significant bit; unused bits are sent as 1s.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "can/id_scheme.hpp"

namespace cgw::can {

// What the encoder does with a physical value outside [minimum, maximum].
enum class OutOfRange : std::uint8_t {
  not_available,  // send the not-available raw value: a measurement we cannot represent
  saturate,       // send the nearest limit: counts and uncertainties ("at least this much")
  wrap,           // reduce modulo the range: angles in [0, 360), rolling counters
};

// Maps a raw value to its VAL_ name, "" for raw values without one.
using ValueNameFn = std::string_view (*)(std::int64_t raw) noexcept;

struct SignalSpec {
  std::string_view name{};
  std::uint8_t start_bit = 0;  // LSB position, Intel numbering (bit 0 = LSB of byte 0)
  std::uint8_t length = 0;     // bits, 1..32
  bool is_signed = false;      // two's complement
  double scale = 1.0;          // physical = offset + raw * scale
  double offset = 0.0;
  double minimum = 0.0;  // physical limits of VALID values (the not-available raw is outside)
  double maximum = 0.0;
  std::string_view unit{};
  std::int64_t not_available_raw = 0;
  // False for the cumulative wrapping counters, whose every raw value is a count: stealing the
  // top value for "not available" would make the wrap skip it and a receiver's modulo-2^n
  // difference wrong. Such a signal always carries a value (its typed field is no optional);
  // not_available_raw is then unused, and a missing value in the generic codec encodes as the
  // minimum (see missing_raw in can/signal_codec.hpp).
  bool has_not_available = true;
  OutOfRange out_of_range = OutOfRange::not_available;
  ValueNameFn value_name = nullptr;  // enumerations only
  std::string_view comment{};        // what it means; the writer appends range and NA rules
  // Multiplexing (DBC "M" and "mN"), for a message with more to say than 8 bytes hold: the
  // multiplexor's raw value (the page) says which page signals a frame carries. A signal with
  // page >= 0 is present only in frames of that page; page -1 is present in every frame.
  bool multiplexor = false;
  std::int16_t page = -1;
};

// True when signal `s` is carried by a frame whose multiplexor is `page_raw` (every signal of a
// message without a multiplexor is).
constexpr bool carried_in(const SignalSpec& s, std::int64_t page_raw) noexcept {
  return s.page < 0 || s.page == page_raw;
}

enum class Sender : std::uint8_t { gateway, service_tool };

struct MessageSpec {
  MessageKind kind{};
  std::string_view name{};
  std::uint8_t dlc = 8;
  Sender sender = Sender::gateway;
  std::uint32_t cycle_time_ms = 0;       // GenMsgCycleTime; 0 = sent on events only
  std::uint32_t fast_cycle_time_ms = 0;  // GenMsgCycleTimeFast; 0 = none
  std::string_view comment{};
  std::span<const SignalSpec> signals{};
};

// The largest signal count of any message (fixed-size arrays in the generic codec).
inline constexpr std::size_t kMaxSignalsPerMessage = 20;

// A multiplexor always occupies bits 0..3 (the low nibble of byte 0; the catalog test checks
// it), so the send queue can tell a multiplexed message's pages apart without the catalog
// (can/tx_queue.hpp, TxClass::periodic_paged).
inline constexpr std::uint8_t kMultiplexorBits = 4;
inline constexpr std::uint8_t kMultiplexorMask = (1u << kMultiplexorBits) - 1u;

// The index of the message's multiplexor signal, or signals.size() when it has none.
constexpr std::size_t multiplexor_index(const MessageSpec& m) noexcept {
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    if (m.signals[i].multiplexor) return i;
  }
  return m.signals.size();
}

}  // namespace cgw::can
