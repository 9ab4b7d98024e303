#include "can/nmea2000/n2k_codec.hpp"

#include <algorithm>

namespace cgw::can::n2k {
namespace {

std::uint64_t payload_bits(std::span<const std::uint8_t> payload) noexcept {
  std::uint64_t p = ~std::uint64_t{0};
  const std::size_t n = std::min<std::size_t>(payload.size(), 8);
  for (std::size_t i = 0; i < n; ++i) {
    p &= ~(std::uint64_t{0xFF} << (8 * i));
    p |= std::uint64_t{payload[i]} << (8 * i);
  }
  return p;
}

bool is_header_signal(const N2kMessageSpec& m, std::size_t i) noexcept {
  return m.proprietary && i < 2;  // ManufacturerCode, IndustryCode come first
}

}  // namespace

bool accepts_length(const N2kMessageSpec& m, std::size_t len) noexcept {
  if (m.kind == N2kMessageKind::iso_request) return len >= m.dlc && len <= CAN_MAX_DLEN;
  return len == m.dlc;
}

N2kId id_for(std::uint32_t pgn, std::uint8_t default_priority, const N2kRoute& r) noexcept {
  return N2kId{.priority = r.priority.value_or(default_priority),
               .pgn = pgn,
               .source = r.source,
               .destination = is_pdu1(pgn) ? r.destination : kGlobalAddress};
}

N2kId id_for(const N2kMessageSpec& m, const N2kRoute& r) noexcept {
  return id_for(m.pgn, m.priority, r);
}

std::optional<ProprietaryHeader> read_proprietary_header(
    std::span<const std::uint8_t> payload) noexcept {
  if (payload.size() < 2) return std::nullopt;
  const auto h = static_cast<std::uint16_t>(payload[0] | payload[1] << 8);
  return ProprietaryHeader{static_cast<std::uint16_t>(h & 0x7FFu),
                           static_cast<std::uint8_t>(h >> 13)};
}

can_frame encode_raw(const N2kMessageSpec& m, const N2kId& id, std::span<const std::int64_t> raw,
                     std::uint16_t manufacturer_code) noexcept {
  std::uint64_t payload = ~std::uint64_t{0};  // reserved bits are 1s
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const SignalSpec& s = m.signals[i];
    payload = insert_raw(payload, s, i < raw.size() ? raw[i] : s.not_available_raw);
  }
  if (m.proprietary) {
    payload = (payload & ~std::uint64_t{0xFFFF}) | proprietary_header(manufacturer_code);
  }
  can_frame f{};
  f.can_id = to_can_id(id);
  f.len = m.dlc;
  for (std::size_t i = 0; i < m.dlc; ++i)
    f.data[i] = static_cast<__u8>(payload >> (8 * i));
  return f;
}

can_frame encode_physical(const N2kMessageSpec& m, const N2kId& id,
                          std::span<const std::optional<double>> physical,
                          std::uint16_t manufacturer_code) noexcept {
  std::array<std::int64_t, kMaxSignalsPerMessage> raw{};
  const std::size_t n = std::min(m.signals.size(), raw.size());
  for (std::size_t i = 0; i < n; ++i) {
    raw[i] = is_header_signal(m, i)
                 ? m.signals[i].not_available_raw
                 : to_raw(m.signals[i], i < physical.size() ? physical[i] : std::nullopt);
  }
  return encode_raw(m, id, std::span<const std::int64_t>(raw.data(), n), manufacturer_code);
}

DecodedSignals decode_signals(const N2kMessageSpec& m,
                              std::span<const std::uint8_t> payload) noexcept {
  DecodedSignals out;
  const std::uint64_t bits = payload_bits(payload);
  for (const SignalSpec& s : m.signals) {
    if (out.count == out.values.size()) break;
    out.values[out.count++] = interpret(s, extract_raw(bits, s));
  }
  return out;
}

std::span<const std::uint8_t> payload_of_frame(const can_frame& f) noexcept {
  if ((f.can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return {};
  return {f.data, std::min<std::size_t>(f.len, CAN_MAX_DLEN)};
}

bool is_message(const N2kMessageSpec& m, const can_frame& f,
                std::uint16_t manufacturer_code) noexcept {
  const auto id = parse_can_id(f.can_id);
  if (!id || id->pgn != m.pgn || !accepts_length(m, f.len)) return false;
  if (!m.proprietary) return true;
  const auto h = read_proprietary_header(payload_of_frame(f));
  return h && h->manufacturer_code == manufacturer_code && h->industry_code == kIndustryMarine;
}

const N2kMessageSpec* identify(const can_frame& f, std::uint16_t manufacturer_code,
                               std::uint8_t gateway_address) noexcept {
  const auto id = parse_can_id(f.can_id);
  if (!id) return nullptr;
  for (const N2kMessageSpec& m : kN2kCatalog) {
    if (!is_message(m, f, manufacturer_code)) continue;
    if (m.direction == N2kDirection::to_gateway && id->destination != gateway_address) continue;
    if (m.direction == N2kDirection::to_tool && id->source != gateway_address) continue;
    return &m;
  }
  return nullptr;
}

}  // namespace cgw::can::n2k
