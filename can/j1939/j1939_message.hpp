// One J1939 parameter group as the kernel's J1939 stack (CAN_J1939 sockets) carries it: PGN,
// addresses, priority and up to 1785 bytes of data. The stack does the transport protocol (BAM to
// global, RTS/CTS to one address) for data over 8 bytes, so a DM1 with many DTCs is one message
// here. Addresses: 0..253 nodes, 254 null ("cannot claim"), 255 global.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace cgw::can::j1939 {

inline constexpr std::size_t kMaxJ1939Data = 1785;  // 255 TP packets of 7 bytes
inline constexpr std::uint8_t kNullAddress = 254;
inline constexpr std::uint8_t kGlobalAddress = 255;

struct J1939Message {
  std::uint32_t pgn = 0;  // 18 bits; for PDU1 PGNs the low byte is 0 (the destination is apart)
  std::uint8_t source = kNullAddress;
  std::uint8_t destination = kGlobalAddress;
  std::uint8_t priority = 6;
  std::uint64_t source_name = 0;  // the sender's NAME when the stack knows it (received only)
  std::array<std::uint8_t, kMaxJ1939Data> data{};
  std::size_t size = 0;
  std::optional<std::chrono::system_clock::time_point> kernel_time;  // received only

  std::span<const std::uint8_t> payload() const noexcept { return {data.data(), size}; }
  void assign(std::span<const std::uint8_t> bytes) noexcept {
    size = bytes.size() < kMaxJ1939Data ? bytes.size() : kMaxJ1939Data;
    for (std::size_t i = 0; i < size; ++i)
      data[i] = bytes[i];
  }
};

}  // namespace cgw::can::j1939
