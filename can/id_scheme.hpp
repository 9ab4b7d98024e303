// How the gateway's native messages get their CAN identifiers: a configurable base ID plus the
// message's slot plus the gateway's node id, so several gateways share one bus
// (docs/can-protocol.md "Identifiers").
//
//   standard (11-bit, default): id = base + slot * 0x10  + node    base 0x500, node 0..15
//   extended (29-bit, option):  id = base + slot * 0x100 + node    base 0x18FF4000, node 0..253
//
// The extended layout is a J1939 Proprietary B frame (priority 6, PGN 0xFF40 + slot) with the
// node id as source address. A lower slot wins arbitration, so heading beats diagnostics.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <linux/can.h>

namespace cgw::can {

// The native messages, in slot (= identifier, = priority) order.
enum class MessageKind : std::uint8_t {
  compass_heading = 0,
  compass_field = 1,
  compass_field_raw = 2,
  gateway_command = 3,
  gateway_command_ack = 4,
  calibration_status = 5,
  calibration_result = 6,
  gateway_health = 7,
};
inline constexpr std::size_t kMessageKindCount = 8;

inline constexpr std::uint32_t kDefaultStandardBaseId = 0x500;
inline constexpr std::uint32_t kDefaultExtendedBaseId = 0x18FF4000;
inline constexpr std::uint8_t kMaxStandardNodeId = 15;
inline constexpr std::uint8_t kMaxExtendedNodeId = 253;  // 254/255 are J1939's null/global

struct IdScheme {
  std::uint32_t base_id = kDefaultStandardBaseId;
  std::uint8_t node_id = 0;
  bool extended = false;

  friend bool operator==(const IdScheme&, const IdScheme&) = default;
};

// The default scheme of a frame format (the shipped DBC is default_scheme(false, 0)).
constexpr IdScheme default_scheme(bool extended, std::uint8_t node_id = 0) noexcept {
  return {extended ? kDefaultExtendedBaseId : kDefaultStandardBaseId, node_id, extended};
}

// Empty when `s` is usable, else why not (for start-up configuration errors): the base must be
// aligned (standard: a multiple of 0x80; extended: of 0x800) so the whole block of 8 slots x all
// nodes fits in the ID space and one mask filter covers it; the node id must be in range.
std::optional<std::string> validate(const IdScheme& s);

// The kernel can_id (CAN_EFF_FLAG set for extended) of message `kind` under `s`.
canid_t can_id(MessageKind kind, const IdScheme& s) noexcept;

// Which native message and node a received can_id is, under the base/format of `s` (any node id);
// nullopt for foreign IDs, remote/error frames and the wrong frame format.
struct IdentifiedId {
  MessageKind kind;
  std::uint8_t node_id;
};
std::optional<IdentifiedId> identify(canid_t id, const IdScheme& s) noexcept;

// Kernel receive filters for what the gateway consumes: GatewayCommand addressed to s.node_id.
// Remote frames pass the filter on purpose, so the gateway can answer them with Malformed.
std::vector<can_filter> gateway_receive_filters(const IdScheme& s);

}  // namespace cgw::can
