// The bounded send queue and its policy (pure, no I/O, no allocation after construction):
//   - a periodic frame replaces its own stale predecessor still waiting (same can_id): the
//     latest value wins and keeps the predecessor's place in line;
//   - when full, the oldest periodic frame is evicted to make room;
//   - must-deliver frames (acknowledgements, results) are never evicted; when the queue holds
//     nothing but must-deliver frames a push is refused and the caller is told so (and counted),
//     never dropped silently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <linux/can.h>

namespace cgw::can {

enum class TxClass : std::uint8_t {
  periodic,      // cyclic data: only the newest value matters
  must_deliver,  // acks and results: each one matters
  // Cyclic data of a multiplexed message (CompassIntegrity): only the newest value of each PAGE
  // matters, so a frame replaces a waiting one with the same ID and the same multiplexor, which
  // the catalog keeps in bits 0..3 (kMultiplexorBits in can/signal_spec.hpp); its pages are
  // different data, not stale copies of each other. Otherwise it is periodic.
  periodic_paged,
};

enum class PushResult : std::uint8_t {
  queued,
  replaced,               // a stale periodic frame with the same ID was overwritten in place
  queued_after_eviction,  // the oldest periodic frame was evicted to make room
  refused,                // full of must-deliver frames: the frame is NOT queued
};

// A frame to send and how much it matters.
struct TxFrame {
  can_frame frame;
  TxClass cls;
};

struct TxQueueCounters {
  std::uint64_t replaced = 0;  // stale periodic frames overwritten
  std::uint64_t evicted = 0;   // periodic frames dropped to make room
  std::uint64_t refused_periodic = 0;
  std::uint64_t refused_must_deliver = 0;
};

class TxQueue {
 public:
  using Entry = TxFrame;

  explicit TxQueue(std::size_t capacity);

  PushResult push(const can_frame& f, TxClass cls) noexcept;
  bool empty() const noexcept { return entries_.empty(); }
  std::size_t size() const noexcept { return entries_.size(); }
  std::size_t capacity() const noexcept { return capacity_; }
  const Entry& front() const noexcept { return entries_.front(); }
  // The next frames to send, in order (at most `n`): one batch for the socket.
  std::span<const Entry> front_run(std::size_t n) const noexcept {
    return {entries_.data(), n < entries_.size() ? n : entries_.size()};
  }
  void pop_front() noexcept { pop_front(1); }
  void pop_front(std::size_t n) noexcept;
  const TxQueueCounters& counters() const noexcept { return counters_; }

 private:
  std::size_t capacity_;
  std::vector<Entry> entries_;  // front = next to send; reserved to capacity_
  TxQueueCounters counters_;
};

}  // namespace cgw::can
