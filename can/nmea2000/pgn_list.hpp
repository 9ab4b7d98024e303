// 126464 PGN List (Transmit and Receive): the PGNs a device sends (function code 0) or reads (1),
// a fast packet (priority 6) answering an ISO Request for 126464. Layout (canboat): function code
// uint8, then one 24-bit little-endian PGN per entry, up to 74 entries (1 + 3 x 74 = 223 bytes,
// the most a fast packet carries). Pure and noexcept.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "can/nmea2000/fast_packet.hpp"
#include "can/nmea2000/fast_packet_assembler.hpp"
#include "can/nmea2000/n2k_codec.hpp"
#include "can/nmea2000/n2k_enums.hpp"
#include "can/nmea2000/n2k_payload.hpp"

namespace cgw::can::n2k {

struct PgnList {
  static constexpr std::uint32_t kPgn = kPgnPgnList;
  static constexpr std::size_t kMaxEntries = 74;
  static constexpr std::uint8_t kPriority = 6;

  PgnListFunction function = PgnListFunction::transmit;
  std::array<std::uint32_t, kMaxEntries> pgns{};
  std::size_t count = 0;

  std::span<const std::uint32_t> view() const noexcept { return {pgns.data(), count}; }
  // Appends `pgn` unless the list is full (then false).
  bool push_back(std::uint32_t pgn) noexcept {
    if (count >= pgns.size()) return false;
    pgns[count++] = pgn;
    return true;
  }

  friend bool operator==(const PgnList& a, const PgnList& b) noexcept {
    return a.function == b.function && std::ranges::equal(a.view(), b.view());
  }
};

// A list with the given entries (at most kMaxEntries are kept).
PgnList make_pgn_list(PgnListFunction function, std::span<const std::uint32_t> pgns) noexcept;

N2kPayload to_payload(const PgnList& m) noexcept;
// nullopt for an empty payload; a trailing partial entry (1 or 2 bytes) is ignored.
std::optional<PgnList> decode_pgn_list(std::span<const std::uint8_t> payload) noexcept;

FastPacketFrames encode(const PgnList& m, const N2kRoute& r, FastPacketEncoder& encoder) noexcept;
std::optional<Received<PgnList>> decode_pgn_list(const FastPacketMessage& packet) noexcept;

}  // namespace cgw::can::n2k
