#include "can/j1939/j1939_codec.hpp"

namespace cgw::can::j1939 {
namespace {

std::uint64_t mask_of(std::uint8_t length) noexcept {
  return length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1u;
}

std::uint64_t payload_bits(std::span<const std::uint8_t> payload) noexcept {
  std::uint64_t p = ~std::uint64_t{0};  // bits beyond the payload read as 1s
  const std::size_t n = payload.size() < 8 ? payload.size() : 8;
  for (std::size_t i = 0; i < n; ++i) {
    p &= ~(std::uint64_t{0xFF} << (8 * i));
    p |= std::uint64_t{payload[i]} << (8 * i);
  }
  return p;
}

}  // namespace

ParameterRange parameter_range(std::uint8_t length_bits, std::uint64_t raw) noexcept {
  const std::uint64_t bits = raw & mask_of(length_bits);
  if (length_bits == 2) {
    if (bits == 3) return ParameterRange::not_available;
    return bits == 2 ? ParameterRange::error : ParameterRange::valid;
  }
  if (length_bits >= 8 && length_bits <= 32 && length_bits % 8 == 0) {
    const std::uint64_t top = bits >> (length_bits - 8);
    if (top == 0xFF) return ParameterRange::not_available;
    if (top == 0xFE) return ParameterRange::error;
    return top >= 0xFB ? ParameterRange::reserved : ParameterRange::valid;
  }
  return bits == mask_of(length_bits) ? ParameterRange::not_available : ParameterRange::valid;
}

SignalValue interpret_parameter(const SignalSpec& s, std::uint32_t spn, std::int64_t raw) noexcept {
  SignalValue v = interpret(s, raw);
  if (spn != 0 && s.value_name == nullptr && v.status == SignalStatus::out_of_range &&
      parameter_range(s.length, static_cast<std::uint64_t>(raw)) == ParameterRange::not_available) {
    v.status = SignalStatus::not_available;
  }
  return v;
}

bool is_numeric_parameter(const J1939MessageSpec& m, std::size_t index) noexcept {
  return index < m.signals.size() && spn_of(m, index) != 0 &&
         m.signals[index].value_name == nullptr;
}

Payload encode_raw(const J1939MessageSpec& m, std::span<const std::int64_t> raw) noexcept {
  std::uint64_t bits = ~std::uint64_t{0};  // unused bits are sent as 1s
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const SignalSpec& s = m.signals[i];
    bits = insert_raw(bits, s, i < raw.size() ? raw[i] : s.not_available_raw);
  }
  Payload out{};
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = static_cast<std::uint8_t>(bits >> (8 * i));
  return out;
}

Payload encode_physical(const J1939MessageSpec& m,
                        std::span<const std::optional<double>> physical) noexcept {
  std::array<std::int64_t, kMaxSignalsPerMessage> raw{};
  const std::size_t n = m.signals.size() < raw.size() ? m.signals.size() : raw.size();
  for (std::size_t i = 0; i < n; ++i) {
    raw[i] = to_raw(m.signals[i], i < physical.size() ? physical[i] : std::nullopt);
  }
  return encode_raw(m, std::span<const std::int64_t>(raw.data(), n));
}

DecodedSignals decode_signals(const J1939MessageSpec& m,
                              std::span<const std::uint8_t> payload) noexcept {
  DecodedSignals out;
  const std::uint64_t bits = payload_bits(payload);
  std::int64_t page = -1;  // a multiplexed native message (CompassIntegrity): its page
  for (const SignalSpec& s : m.signals) {
    if (s.multiplexor) page = extract_raw(bits, s);
  }
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    if (out.count == out.values.size()) break;
    const SignalSpec& s = m.signals[i];
    out.values[out.count++] = carried_in(s, page)
                                  ? interpret_parameter(s, spn_of(m, i), extract_raw(bits, s))
                                  : SignalValue{SignalStatus::absent, 0, 0.0};
  }
  return out;
}

bool accepts_length(const J1939MessageSpec& m, std::size_t size) noexcept {
  return m.native ? size == kJ1939Dlc : size >= kJ1939Dlc;
}

const J1939MessageSpec* identify(const J1939Id& id, std::uint8_t gateway_address) noexcept {
  if (id.pgn == kPgnProprietaryA) {
    if (id.destination == gateway_address) {
      return &j1939_message_spec(J1939MessageKind::gateway_command);
    }
    if (id.source == gateway_address) {
      return &j1939_message_spec(J1939MessageKind::gateway_command_ack);
    }
    return nullptr;
  }
  for (const J1939MessageSpec& m : kJ1939Catalog) {
    if (m.pgn != id.pgn) continue;
    if (m.native && id.source != gateway_address) return nullptr;
    return &m;
  }
  return nullptr;
}

J1939Id id_for(const J1939MessageSpec& m, std::uint8_t gateway_address,
               std::uint8_t tool_address) noexcept {
  J1939Id id{.priority = m.priority, .pgn = m.pgn, .source = gateway_address};
  switch (m.direction) {
    case J1939Direction::broadcast:
      break;
    case J1939Direction::to_gateway:
      id.source = tool_address;
      id.destination = gateway_address;
      break;
    case J1939Direction::to_tool:
      id.destination = tool_address;
      break;
  }
  return id;
}

const J1939MessageSpec& spec_for_native(MessageKind kind) noexcept {
  for (const J1939MessageSpec& m : kJ1939Catalog) {
    if (m.native == kind) return m;
  }
  return kJ1939Catalog.front();  // unreachable: every native message is in the catalog (tested)
}

}  // namespace cgw::can::j1939
