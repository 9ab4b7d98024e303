#include "can/id_scheme.hpp"

#include <cstdio>

namespace cgw::can {
namespace {

struct Layout {
  std::uint32_t slot_stride;
  std::uint32_t alignment;  // block size: slots * stride
  std::uint32_t id_mask;
  std::uint8_t max_node;
};

constexpr Layout layout(bool extended) noexcept {
  return extended ? Layout{0x100, 0x800, CAN_EFF_MASK, kMaxExtendedNodeId}
                  : Layout{0x10, 0x80, CAN_SFF_MASK, kMaxStandardNodeId};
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
           " for " + format + " identifiers";
  }
  if (s.node_id > l.max_node) {
    return "CAN node id " + std::to_string(s.node_id) + " is out of range 0.." +
           std::to_string(l.max_node) + " for " + format + " identifiers";
  }
  return std::nullopt;
}

canid_t can_id(MessageKind kind, const IdScheme& s) noexcept {
  const Layout l = layout(s.extended);
  const std::uint32_t id =
      (s.base_id + static_cast<std::uint32_t>(kind) * l.slot_stride + s.node_id) & l.id_mask;
  return s.extended ? (id | CAN_EFF_FLAG) : id;
}

std::optional<IdentifiedId> identify(canid_t id, const IdScheme& s) noexcept {
  if ((id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return std::nullopt;
  if (((id & CAN_EFF_FLAG) != 0) != s.extended) return std::nullopt;
  const Layout l = layout(s.extended);
  const std::uint32_t raw = id & l.id_mask;
  if (raw < s.base_id || raw - s.base_id >= l.alignment) return std::nullopt;
  const std::uint32_t offset = raw - s.base_id;
  const std::uint32_t slot = offset / l.slot_stride;
  const std::uint32_t node = offset % l.slot_stride;
  if (slot >= kMessageKindCount || node > l.max_node) return std::nullopt;
  return IdentifiedId{static_cast<MessageKind>(slot), static_cast<std::uint8_t>(node)};
}

std::vector<can_filter> gateway_receive_filters(const IdScheme& s) {
  // The mask includes the EFF flag, so a standard command ID never matches an extended frame
  // with the same low bits (and vice versa); it leaves out CAN_RTR_FLAG (see the header).
  const canid_t mask = (s.extended ? CAN_EFF_MASK : CAN_SFF_MASK) | CAN_EFF_FLAG;
  return {can_filter{can_id(MessageKind::gateway_command, s), mask}};
}

}  // namespace cgw::can
