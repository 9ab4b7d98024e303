#include "can/nmea2000/pgn_list.hpp"

namespace cgw::can::n2k {

PgnList make_pgn_list(PgnListFunction function, std::span<const std::uint32_t> pgns) noexcept {
  PgnList m;
  m.function = function;
  for (const std::uint32_t pgn : pgns) {
    if (!m.push_back(pgn)) break;
  }
  return m;
}

N2kPayload to_payload(const PgnList& m) noexcept {
  N2kPayload p;
  p.push_back(static_cast<std::uint8_t>(m.function));
  for (const std::uint32_t pgn : m.view()) {
    p.push_back(static_cast<std::uint8_t>(pgn & 0xFFu));
    p.push_back(static_cast<std::uint8_t>((pgn >> 8) & 0xFFu));
    p.push_back(static_cast<std::uint8_t>((pgn >> 16) & 0xFFu));
  }
  return p;
}

std::optional<PgnList> decode_pgn_list(std::span<const std::uint8_t> p) noexcept {
  if (p.empty()) return std::nullopt;
  PgnList m;
  m.function = static_cast<PgnListFunction>(p[0]);
  for (std::size_t at = 1; at + 3 <= p.size(); at += 3) {
    const std::uint32_t pgn =
        std::uint32_t{p[at]} | std::uint32_t{p[at + 1]} << 8 | std::uint32_t{p[at + 2]} << 16;
    if (!m.push_back(pgn)) break;
  }
  return m;
}

FastPacketFrames encode(const PgnList& m, const N2kRoute& r, FastPacketEncoder& encoder) noexcept {
  const N2kPayload p = to_payload(m);
  return encoder.encode(id_for(PgnList::kPgn, PgnList::kPriority, r), p.view());
}

std::optional<Received<PgnList>> decode_pgn_list(const FastPacketMessage& packet) noexcept {
  if (packet.id.pgn != PgnList::kPgn) return std::nullopt;
  const auto m = decode_pgn_list(packet.payload.view());
  if (!m) return std::nullopt;
  return Received<PgnList>{packet.id, *m};
}

}  // namespace cgw::can::n2k
