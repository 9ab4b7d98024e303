// Reassembles NMEA 2000 fast packets (can/nmea2000/fast_packet.hpp) from received frames, per
// (source address, PGN), with bounded memory: at most kMaxConcurrent packets in progress, the
// one that has waited longest evicted when another starts. Pure and noexcept: the caller passes
// the receive time; nothing is allocated.
//
// A partial packet is dropped (and counted) when
//   - a frame arrives out of order (a frame lost, repeated or reordered),
//   - a frame with another sequence counter arrives before it is complete (the sender started a
//     new packet: a new first frame then starts that one),
//   - more than kFrameTimeout passes between two of its frames. 750 ms is ISO 11783-3's T1
//     (the longest gap between the packets of a multi-packet message), which NMEA 2000 also
//     applies to fast packets; a normal sender puts its frames back to back.
// A non-first frame without a packet in progress (we joined mid-packet) is ignored and counted.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>

#include <linux/can.h>

#include "can/nmea2000/n2k_id.hpp"
#include "can/nmea2000/n2k_payload.hpp"

namespace cgw::can::n2k {

struct FastPacketCounters {
  std::uint64_t completed = 0;
  std::uint64_t out_of_order = 0;      // partial dropped: frame index not the expected one
  std::uint64_t sequence_changed = 0;  // partial dropped: another sequence counter came first
  std::uint64_t timed_out = 0;         // partial dropped: more than kFrameTimeout between frames
  std::uint64_t evicted = 0;           // partial dropped: all slots busy, oldest made room
  std::uint64_t without_start = 0;     // non-first frame with no packet in progress: ignored
  std::uint64_t malformed = 0;         // frame too short, length 0 or > 223: ignored / dropped

  friend bool operator==(const FastPacketCounters&, const FastPacketCounters&) = default;
};

struct FastPacketMessage {
  N2kId id{};  // of the last frame (priority, destination as it carried)
  N2kPayload payload{};
  std::uint8_t sequence = 0;  // the packet's 3-bit sequence counter
  std::size_t frames = 0;
};

class FastPacketAssembler {
 public:
  static constexpr std::chrono::milliseconds kFrameTimeout{750};
  static constexpr std::size_t kMaxConcurrent = 16;
  using Clock = std::chrono::steady_clock;

  // Feeds one frame of a fast-packet PGN (the caller knows which PGNs are fast packets); returns
  // the message when this frame completes it.
  std::optional<FastPacketMessage> push(const N2kId& id, const can_frame& f,
                                        Clock::time_point now) noexcept;

  const FastPacketCounters& counters() const noexcept { return counters_; }
  std::size_t in_progress() const noexcept;
  void clear() noexcept;

 private:
  struct Slot {
    bool used = false;
    std::uint8_t source = 0;
    std::uint32_t pgn = 0;
    std::uint8_t sequence = 0;
    std::uint8_t next_index = 0;
    std::size_t expected = 0;
    N2kPayload payload;
    Clock::time_point last{};
  };
  Slot* find(std::uint8_t source, std::uint32_t pgn) noexcept;
  Slot& allocate() noexcept;
  void expire(Clock::time_point now) noexcept;

  std::array<Slot, kMaxConcurrent> slots_{};
  FastPacketCounters counters_{};
};

}  // namespace cgw::can::n2k
