#include "can/id_scheme.hpp"

#include <cstdio>

namespace cgw::can {
namespace {

struct Layout {
  std::uint32_t slot_stride;
  std::uint32_t alignment;  // block size: kSlotCount * stride
  std::uint32_t id_mask;
  std::uint8_t max_node;
};

constexpr Layout layout(bool extended) noexcept {
  return extended ? Layout{0x100, kSlotCount * 0x100, CAN_EFF_MASK, kMaxExtendedNodeId}
                  : Layout{0x10, kSlotCount * 0x10, CAN_SFF_MASK, kMaxStandardNodeId};
}

// 29-bit identifier fields (J1939-21): priority 28..26, EDP/DP 25..24, PF 23..16, PS 15..8
// (the destination of a PDU1 frame), source address 7..0.
constexpr std::uint32_t kPriorityMask = 0x1C000000;
constexpr std::uint32_t kPageAndFormatMask = 0x03FF0000;  // EDP, DP, PF
constexpr std::uint32_t kCommandPageAndFormat = kCommandPgn << 8;

constexpr bool is_addressed_pair(MessageKind kind) noexcept {
  return kind == MessageKind::gateway_command || kind == MessageKind::gateway_command_ack;
}

constexpr std::uint32_t proprietary_a(const IdScheme& s, std::uint8_t destination,
                                      std::uint8_t source) noexcept {
  return (s.base_id & kPriorityMask) | kCommandPageAndFormat | (std::uint32_t{destination} << 8) |
         source;
}

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%X", v);
  return buf;
}

}  // namespace

std::optional<std::string> validate(const IdScheme& s) {
  const Layout l = layout(s.extended);
  const char* format = s.extended ? "extended (29-bit)" : "standard (11-bit)";
  if (s.base_id > l.id_mask) {
    return "CAN base ID " + hex(s.base_id) + " does not fit a " + format + " identifier";
  }
  if (s.base_id % l.alignment != 0) {
    return "CAN base ID " + hex(s.base_id) + " must be a multiple of " + hex(l.alignment) +
           " for " + format + " identifiers (a block of 16 slots)";
  }
  if (s.extended && (s.base_id & kPageAndFormatMask) == kCommandPageAndFormat) {
    return "CAN base ID " + hex(s.base_id) +
           " would put the messages on PGN 0xEF00, where the 29-bit GatewayCommand and "
           "GatewayCommandAck are (J1939 Proprietary A)";
  }
  if (s.node_id > l.max_node) {
    return "CAN node id " + std::to_string(s.node_id) + " is out of range 0.." +
           std::to_string(l.max_node) + " for " + format + " identifiers";
  }
  return std::nullopt;
}

canid_t can_id(MessageKind kind, const IdScheme& s, std::uint8_t peer) noexcept {
  if (s.extended && is_addressed_pair(kind)) {
    const std::uint32_t id = kind == MessageKind::gateway_command
                                 ? proprietary_a(s, s.node_id, peer)
                                 : proprietary_a(s, peer, s.node_id);
    return id | CAN_EFF_FLAG;
  }
  const Layout l = layout(s.extended);
  const std::uint32_t id =
      (s.base_id + static_cast<std::uint32_t>(kind) * l.slot_stride + s.node_id) & l.id_mask;
  return s.extended ? (id | CAN_EFF_FLAG) : id;
}

canid_t command_id(const IdScheme& s, std::uint8_t sender) noexcept {
  return can_id(MessageKind::gateway_command, s, sender);
}

canid_t ack_id(const IdScheme& s, std::uint8_t to) noexcept {
  return can_id(MessageKind::gateway_command_ack, s, to);
}

std::optional<IdentifiedId> identify(canid_t id, const IdScheme& s) noexcept {
  if ((id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return std::nullopt;
  if (((id & CAN_EFF_FLAG) != 0) != s.extended) return std::nullopt;
  const Layout l = layout(s.extended);
  const std::uint32_t raw = id & l.id_mask;

  if (s.extended && (raw & kPageAndFormatMask) == kCommandPageAndFormat) {
    // The command pair, at any priority (a J1939 tool may pick its own). 254 (null) and 255
    // (global) are no node's address: neither sends a command nor can be answered.
    const auto destination = static_cast<std::uint8_t>(raw >> 8);
    const auto source = static_cast<std::uint8_t>(raw);
    if (destination > l.max_node || source > l.max_node) return std::nullopt;
    if (destination == s.node_id) {
      return IdentifiedId{MessageKind::gateway_command, destination, source};
    }
    if (source == s.node_id) {
      return IdentifiedId{MessageKind::gateway_command_ack, source, destination};
    }
    return std::nullopt;
  }

  if (raw < s.base_id || raw - s.base_id >= l.alignment) return std::nullopt;
  const std::uint32_t offset = raw - s.base_id;
  const auto slot = static_cast<MessageKind>(offset / l.slot_stride);
  const std::uint32_t node = offset % l.slot_stride;
  if (offset / l.slot_stride >= kMessageKindCount || node > l.max_node) return std::nullopt;
  // 29-bit: the pair's Proprietary B slots are unused (they moved to Proprietary A).
  if (s.extended && is_addressed_pair(slot)) return std::nullopt;
  return IdentifiedId{slot, static_cast<std::uint8_t>(node), std::nullopt};
}

std::vector<can_filter> gateway_receive_filters(const IdScheme& s) {
  // The mask includes the EFF flag, so a standard command ID never matches an extended frame
  // with the same low bits (and vice versa); it leaves out CAN_RTR_FLAG (see the header).
  if (s.extended) {
    // PDU1 PGN 0xEF00 to our node: any priority, any source address.
    const canid_t mask = kPageAndFormatMask | 0xFF00u | CAN_EFF_FLAG;
    return {can_filter{proprietary_a(s, s.node_id, 0) | CAN_EFF_FLAG, mask}};
  }
  const canid_t mask = CAN_SFF_MASK | CAN_EFF_FLAG;
  return {can_filter{can_id(MessageKind::gateway_command, s), mask}};
}

}  // namespace cgw::can
