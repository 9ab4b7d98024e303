#include "can/nmea2000/fast_packet_assembler.hpp"

#include <algorithm>

#include "can/nmea2000/fast_packet.hpp"

namespace cgw::can::n2k {

FastPacketAssembler::Slot* FastPacketAssembler::find(std::uint8_t source,
                                                     std::uint32_t pgn) noexcept {
  for (Slot& s : slots_) {
    if (s.used && s.source == source && s.pgn == pgn) return &s;
  }
  return nullptr;
}

FastPacketAssembler::Slot& FastPacketAssembler::allocate() noexcept {
  Slot* oldest = &slots_[0];
  for (Slot& s : slots_) {
    if (!s.used) return s;
    if (s.last < oldest->last) oldest = &s;
  }
  ++counters_.evicted;
  oldest->used = false;
  return *oldest;
}

void FastPacketAssembler::expire(Clock::time_point now) noexcept {
  for (Slot& s : slots_) {
    if (s.used && now - s.last > kFrameTimeout) {
      s.used = false;
      ++counters_.timed_out;
    }
  }
}

std::size_t FastPacketAssembler::in_progress() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.used; }));
}

void FastPacketAssembler::clear() noexcept {
  for (Slot& s : slots_)
    s.used = false;
}

std::optional<FastPacketMessage> FastPacketAssembler::push(const N2kId& id, const can_frame& f,
                                                           Clock::time_point now) noexcept {
  expire(now);
  if ((f.can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0 || f.len < 1) {
    ++counters_.malformed;
    return std::nullopt;
  }
  const std::size_t len = std::min<std::size_t>(f.len, CAN_MAX_DLEN);
  const auto sequence = static_cast<std::uint8_t>(f.data[0] >> 5);
  const auto index = static_cast<std::uint8_t>(f.data[0] & 0x1Fu);
  Slot* slot = find(id.source, id.pgn);

  if (index == 0) {
    if (slot != nullptr) {  // a new packet before the previous one completed
      ++(slot->sequence != sequence ? counters_.sequence_changed : counters_.out_of_order);
      slot->used = false;
    }
    const std::size_t total = len >= 2 ? f.data[1] : 0;
    if (total == 0 || total > kMaxFastPacketPayload ||
        len < 2 + std::min(total, kFastPacketFirstFrameBytes)) {
      ++counters_.malformed;
      return std::nullopt;
    }
    slot = &allocate();
    slot->used = true;
    slot->source = id.source;
    slot->pgn = id.pgn;
    slot->sequence = sequence;
    slot->next_index = 1;
    slot->expected = total;
    slot->payload.size = 0;
    for (std::size_t i = 2; i < len && slot->payload.size < total; ++i)
      slot->payload.push_back(f.data[i]);
  } else {
    if (slot == nullptr) {
      ++counters_.without_start;
      return std::nullopt;
    }
    if (slot->sequence != sequence) {
      ++counters_.sequence_changed;
      slot->used = false;
      ++counters_.without_start;  // this frame belongs to a packet whose start we missed
      return std::nullopt;
    }
    if (index != slot->next_index) {
      ++counters_.out_of_order;
      slot->used = false;
      return std::nullopt;
    }
    const std::size_t wanted =
        std::min(slot->expected - slot->payload.size, kFastPacketNextFrameBytes);
    if (len < 1 + wanted) {
      ++counters_.malformed;
      slot->used = false;
      return std::nullopt;
    }
    for (std::size_t i = 1; i <= wanted; ++i)
      slot->payload.push_back(f.data[i]);
    ++slot->next_index;
  }
  slot->last = now;

  if (slot->payload.size < slot->expected) return std::nullopt;
  FastPacketMessage done{id, slot->payload, slot->sequence, slot->next_index};
  slot->used = false;
  ++counters_.completed;
  return done;
}

}  // namespace cgw::can::n2k
