#include "can/nmea2000/n2k_id.hpp"

namespace cgw::can::n2k {

canid_t to_can_id(const N2kId& id) noexcept {
  const std::uint32_t pgn = id.pgn & 0x3FFFFu;
  std::uint32_t raw = (std::uint32_t{id.priority} & 0x7u) << 26 | std::uint32_t{id.source};
  if (is_pdu1(pgn)) {
    raw |= (pgn & 0x3FF00u) << 8 | std::uint32_t{id.destination} << 8;
  } else {
    raw |= pgn << 8;
  }
  return raw | CAN_EFF_FLAG;
}

std::optional<N2kId> parse_can_id(canid_t id) noexcept {
  if ((id & CAN_EFF_FLAG) == 0 || (id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return std::nullopt;
  const std::uint32_t raw = id & CAN_EFF_MASK;
  const std::uint32_t pf = (raw >> 16) & 0xFFu;
  const std::uint32_t ps = (raw >> 8) & 0xFFu;
  const std::uint32_t rdp = (raw >> 24) & 0x3u;
  N2kId out;
  out.priority = static_cast<std::uint8_t>((raw >> 26) & 0x7u);
  out.source = static_cast<std::uint8_t>(raw & 0xFFu);
  if (pf < 240u) {
    out.pgn = rdp << 16 | pf << 8;
    out.destination = static_cast<std::uint8_t>(ps);
  } else {
    out.pgn = rdp << 16 | pf << 8 | ps;
    out.destination = kGlobalAddress;
  }
  return out;
}

}  // namespace cgw::can::n2k
