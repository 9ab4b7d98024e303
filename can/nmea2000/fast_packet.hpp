// NMEA 2000 fast packets: one PGN of up to 223 bytes sent as up to 32 frames of 8 bytes.
//
//   frame 0:  byte 0 = sequence counter (3 bits, high) | frame counter 0 (5 bits, low),
//             byte 1 = total payload length, bytes 2..7 = payload bytes 0..5
//   frame n:  byte 0 = sequence counter | n, bytes 1..7 = the next 7 payload bytes
// The last frame is padded with 0xFF; every frame has DLC 8. The sequence counter (0..7, then 0)
// changes from one packet of a PGN to the next, so a receiver can tell two packets apart.
// Encoding is pure and noexcept; frames come back in a fixed-capacity value.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <linux/can.h>

#include "can/nmea2000/n2k_id.hpp"
#include "can/nmea2000/n2k_payload.hpp"

namespace cgw::can::n2k {

inline constexpr std::size_t kMaxFastPacketFrames = 32;
inline constexpr std::size_t kFastPacketFirstFrameBytes = 6;
inline constexpr std::size_t kFastPacketNextFrameBytes = 7;

struct FastPacketFrames {
  std::array<can_frame, kMaxFastPacketFrames> frames{};
  std::size_t count = 0;  // 0: the payload was longer than 223 bytes, nothing to send

  std::span<const can_frame> view() const noexcept { return {frames.data(), count}; }
};

// How many frames a payload of `size` bytes takes (0 when size > 223).
constexpr std::size_t fast_packet_frame_count(std::size_t size) noexcept {
  if (size > kMaxFastPacketPayload) return 0;
  if (size <= kFastPacketFirstFrameBytes) return 1;
  return 1 + (size - kFastPacketFirstFrameBytes + kFastPacketNextFrameBytes - 1) /
                 kFastPacketNextFrameBytes;
}

// The frames of one packet with sequence counter `sequence` (its low 3 bits).
FastPacketFrames encode_fast_packet(const N2kId& id, std::span<const std::uint8_t> payload,
                                    std::uint8_t sequence) noexcept;

// Keeps the 3-bit sequence counter of each PGN it has sent (up to kMaxPgns PGNs; a further PGN
// shares the last slot's counter, which still changes from packet to packet).
class FastPacketEncoder {
 public:
  static constexpr std::size_t kMaxPgns = 16;

  // The next packet of id.pgn; advances that PGN's counter (also when nothing could be encoded,
  // harmlessly).
  FastPacketFrames encode(const N2kId& id, std::span<const std::uint8_t> payload) noexcept;

  // The counter the next packet of `pgn` will carry (0 for a PGN not sent yet).
  std::uint8_t next_sequence(std::uint32_t pgn) const noexcept;
  // Sets it (low 3 bits), e.g. to resume after a restart.
  void set_next_sequence(std::uint32_t pgn, std::uint8_t sequence) noexcept;

 private:
  struct Slot {
    std::uint32_t pgn = 0;
    std::uint8_t next = 0;
  };
  Slot& slot_for(std::uint32_t pgn) noexcept;

  std::array<Slot, kMaxPgns> slots_{};
  std::size_t used_ = 0;
};

}  // namespace cgw::can::n2k
