// A PGN's data bytes as a fixed-capacity value (no allocation): up to 223 bytes, the most a
// NMEA 2000 fast packet carries. Single-frame PGNs use the first 8.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace cgw::can::n2k {

inline constexpr std::size_t kMaxFastPacketPayload = 223;  // 6 + 31 * 7

struct N2kPayload {
  std::array<std::uint8_t, kMaxFastPacketPayload> bytes{};
  std::size_t size = 0;

  std::span<const std::uint8_t> view() const noexcept { return {bytes.data(), size}; }
  // Appends `b` unless full (then false, nothing written).
  bool push_back(std::uint8_t b) noexcept {
    if (size >= bytes.size()) return false;
    bytes[size++] = b;
    return true;
  }
};

}  // namespace cgw::can::n2k
