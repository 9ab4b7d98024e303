#include "can/nmea2000/fast_packet.hpp"

namespace cgw::can::n2k {

FastPacketFrames encode_fast_packet(const N2kId& id, std::span<const std::uint8_t> payload,
                                    std::uint8_t sequence) noexcept {
  FastPacketFrames out;
  const std::size_t frames = fast_packet_frame_count(payload.size());
  if (frames == 0) return out;
  const canid_t can_id = to_can_id(id);
  const auto seq_bits = static_cast<std::uint8_t>((sequence & 0x7u) << 5);
  std::size_t next = 0;  // next payload byte
  for (std::size_t n = 0; n < frames; ++n) {
    can_frame& f = out.frames[n];
    f.can_id = can_id;
    f.len = CAN_MAX_DLEN;
    f.data[0] = static_cast<__u8>(seq_bits | n);
    std::size_t pos = 1;
    if (n == 0) f.data[pos++] = static_cast<__u8>(payload.size());
    for (; pos < CAN_MAX_DLEN; ++pos)
      f.data[pos] = next < payload.size() ? payload[next++] : std::uint8_t{0xFF};
  }
  out.count = frames;
  return out;
}

FastPacketEncoder::Slot& FastPacketEncoder::slot_for(std::uint32_t pgn) noexcept {
  for (std::size_t i = 0; i < used_; ++i) {
    if (slots_[i].pgn == pgn) return slots_[i];
  }
  if (used_ < slots_.size()) {
    slots_[used_] = Slot{pgn, 0};
    return slots_[used_++];
  }
  return slots_.back();
}

FastPacketFrames FastPacketEncoder::encode(const N2kId& id,
                                           std::span<const std::uint8_t> payload) noexcept {
  Slot& s = slot_for(id.pgn);
  const std::uint8_t seq = s.next;
  s.next = static_cast<std::uint8_t>((seq + 1u) & 0x7u);
  return encode_fast_packet(id, payload, seq);
}

std::uint8_t FastPacketEncoder::next_sequence(std::uint32_t pgn) const noexcept {
  for (std::size_t i = 0; i < used_; ++i) {
    if (slots_[i].pgn == pgn) return slots_[i].next;
  }
  return used_ < slots_.size() ? std::uint8_t{0} : slots_.back().next;
}

void FastPacketEncoder::set_next_sequence(std::uint32_t pgn, std::uint8_t sequence) noexcept {
  slot_for(pgn).next = static_cast<std::uint8_t>(sequence & 0x7u);
}

}  // namespace cgw::can::n2k
