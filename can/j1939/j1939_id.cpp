#include "can/j1939/j1939_id.hpp"

namespace cgw::can::j1939 {

canid_t to_can_id(const J1939Id& id) noexcept {
  const std::uint32_t pgn = id.pgn & 0x3FFFFu;
  std::uint32_t raw = (std::uint32_t{id.priority} & 0x7u) << 26 | std::uint32_t{id.source};
  if (is_pdu1_pgn(pgn)) {
    raw |= (pgn & 0x3FF00u) << 8 | std::uint32_t{id.destination} << 8;
  } else {
    raw |= pgn << 8;
  }
  return raw | CAN_EFF_FLAG;
}

std::optional<J1939Id> parse_can_id(canid_t id) noexcept {
  if ((id & CAN_EFF_FLAG) == 0 || (id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return std::nullopt;
  const std::uint32_t raw = id & CAN_EFF_MASK;
  const std::uint32_t pf = (raw >> 16) & 0xFFu;
  const std::uint32_t ps = (raw >> 8) & 0xFFu;
  const std::uint32_t page = (raw >> 24) & 0x3u;  // EDP, DP
  J1939Id out;
  out.priority = static_cast<std::uint8_t>((raw >> 26) & 0x7u);
  out.source = static_cast<std::uint8_t>(raw & 0xFFu);
  if (pf < 240u) {
    out.pgn = page << 16 | pf << 8;
    out.destination = static_cast<std::uint8_t>(ps);
  } else {
    out.pgn = page << 16 | pf << 8 | ps;
    out.destination = kGlobalAddress;
  }
  return out;
}

can_frame make_frame(const J1939Id& id, std::span<const std::uint8_t> payload) noexcept {
  can_frame f{};
  f.can_id = to_can_id(id);
  const std::size_t n = payload.size() < CAN_MAX_DLEN ? payload.size() : CAN_MAX_DLEN;
  f.len = static_cast<__u8>(n);
  for (std::size_t i = 0; i < n; ++i)
    f.data[i] = payload[i];
  return f;
}

}  // namespace cgw::can::j1939
