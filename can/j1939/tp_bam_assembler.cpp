#include "can/j1939/tp_bam_assembler.hpp"

#include "can/j1939/j1939_message.hpp"

namespace cgw::can::j1939 {
namespace {

constexpr std::size_t kBytesPerPacket = 7;

}  // namespace

std::optional<TpConnectionManagement> parse_tp_cm(std::span<const std::uint8_t> payload) noexcept {
  if (payload.size() != 8) return std::nullopt;
  return TpConnectionManagement{.control = payload[0],
                                .size = static_cast<std::uint16_t>(payload[1] | payload[2] << 8),
                                .packets = payload[3],
                                .pgn = std::uint32_t{payload[5]} | std::uint32_t{payload[6]} << 8 |
                                       (std::uint32_t{payload[7]} & 0x3u) << 16};
}

BamAssembler::Step BamAssembler::on_connection_management(std::uint8_t source,
                                                          std::span<const std::uint8_t> payload) {
  Step step;
  const auto cm = parse_tp_cm(payload);
  if (!cm) {
    step.note = "TP.CM frame without 8 data bytes";
    return step;
  }
  step.pgn = cm->pgn;
  step.size = cm->size;
  step.packets = cm->packets;
  if (cm->control != kTpControlBam) {
    step.note = "not a BAM";
    return step;
  }
  const std::size_t needed = (std::size_t{cm->size} + kBytesPerPacket - 1) / kBytesPerPacket;
  if (cm->size < 9 || cm->size > kMaxJ1939Data || cm->packets != needed) {
    partial_.erase(source);
    step.note = "BAM with an impossible size or packet count";
    return step;
  }
  const bool replaced = partial_.erase(source) > 0;
  Partial& p = partial_[source];
  p = Partial{.pgn = cm->pgn, .size = cm->size, .packets = cm->packets, .next = 1, .data = {}};
  p.data.reserve(std::size_t{cm->packets} * kBytesPerPacket);
  step.kind = Step::Kind::started;
  if (replaced) step.note = "replaces an unfinished message from this source";
  return step;
}

BamAssembler::Step BamAssembler::on_data_transfer(std::uint8_t source,
                                                  std::span<const std::uint8_t> payload) {
  Step step;
  const auto it = partial_.find(source);
  if (payload.empty()) {
    step.note = "TP.DT frame without data";
    return step;
  }
  step.sequence = payload[0];
  if (it == partial_.end()) {
    step.note = "no BAM in progress from this source";
    return step;
  }
  Partial& p = it->second;
  step.pgn = p.pgn;
  step.size = p.size;
  step.packets = p.packets;
  if (payload.size() != 8 || payload[0] != p.next) {
    partial_.erase(it);
    step.note = payload.size() != 8 ? "TP.DT frame without 8 data bytes: message dropped"
                                    : "packet out of order: message dropped";
    return step;
  }
  p.data.insert(p.data.end(), payload.begin() + 1, payload.end());
  if (p.next < p.packets) {
    ++p.next;
    step.kind = Step::Kind::packet;
    return step;
  }
  done_ = std::move(p.data);
  done_.resize(p.size);
  partial_.erase(it);
  step.kind = Step::Kind::completed;
  step.payload = done_;
  return step;
}

}  // namespace cgw::can::j1939
