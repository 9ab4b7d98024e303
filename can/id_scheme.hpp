// How the gateway's native messages get their CAN identifiers: a configurable base ID plus the
// message's slot plus the gateway's node id, so several gateways share one bus
// (docs/can-protocol.md "Identifiers").
//
//   standard (11-bit, default): id = base + slot * 0x10  + node    base 0x500, node 0..15
//   extended (29-bit, option):  id = base + slot * 0x100 + node    base 0x18FF4000, node 0..253
//
// A base covers a block of 16 slots (11 used; the rest is room to grow without moving the base
// or the filters). The extended layout is a J1939 Proprietary B frame (priority 6, PGN 0xFF40 +
// slot) with the node id as source address, except for the addressed command pair, which is
// J1939 Proprietary A (PGN 61184 = 0xEF00, PDU1) as in the J1939 profile: Proprietary B cannot
// be addressed, and a J1939 tool sends from its own address, not from the gateway's:
//
//   GatewayCommand     priority of the base | 0xEF << 16 | node << 8 | sender    e.g. 18EF00F9
//   GatewayCommandAck  priority of the base | 0xEF << 16 | tool << 8 | node      e.g. 18EFF900
//
// A lower slot wins arbitration, so heading beats diagnostics.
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
  gateway_counters = 8,
  gateway_drops = 9,
  compass_integrity = 10,
};
inline constexpr std::size_t kMessageKindCount = 11;
// The slots one base reserves (kMessageKindCount of them are used).
inline constexpr std::size_t kSlotCount = 16;

inline constexpr std::uint32_t kDefaultStandardBaseId = 0x500;
inline constexpr std::uint32_t kDefaultExtendedBaseId = 0x18FF4000;
inline constexpr std::uint8_t kMaxStandardNodeId = 15;
inline constexpr std::uint8_t kMaxExtendedNodeId = 253;  // 254/255 are J1939's null/global
// The 29-bit command pair's PGN: J1939 Proprietary A, addressed (PDU1).
inline constexpr std::uint32_t kCommandPgn = 0xEF00;
// The service tool's address where one must be assumed: the 29-bit DBC's GatewayCommand and
// GatewayCommandAck identifiers (J1939's "off-board diagnostic-service tool #1", as in the J1939
// profile's DBC). The gateway itself takes commands from any address.
inline constexpr std::uint8_t kDefaultToolAddress = 249;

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
// aligned (standard: a multiple of 0x100; extended: of 0x1000) so the whole block of 16 slots x
// all nodes fits in the ID space and one mask filter covers it; an extended base must not lie on
// the command pair's PGN 0xEF00; the node id must be in range.
std::optional<std::string> validate(const IdScheme& s);

// The kernel can_id (CAN_EFF_FLAG set for extended) of message `kind` of node s.node_id. `peer`
// matters only for the 29-bit command pair: the sender of a GatewayCommand, the destination of
// a GatewayCommandAck (the default is the DBC's tool); standard IDs carry no address.
canid_t can_id(MessageKind kind, const IdScheme& s,
               std::uint8_t peer = kDefaultToolAddress) noexcept;
// GatewayCommand from `sender` to node s.node_id; GatewayCommandAck from it to `to`.
canid_t command_id(const IdScheme& s, std::uint8_t sender) noexcept;
canid_t ack_id(const IdScheme& s, std::uint8_t to) noexcept;

// Which native message and node a received can_id is, under the base/format of `s`: any node id
// for the broadcast messages; the 29-bit command pair relative to node s.node_id (a Proprietary
// A frame to it is a GatewayCommand, any priority, one from it a GatewayCommandAck). nullopt for
// foreign IDs, remote/error frames and the wrong frame format.
struct IdentifiedId {
  MessageKind kind;
  std::uint8_t node_id;  // the gateway's node: a command's destination, every other's source
  // 29-bit command pair only: a command's sender (its source address), an ack's destination.
  std::optional<std::uint8_t> peer;
};
std::optional<IdentifiedId> identify(canid_t id, const IdScheme& s) noexcept;

// Kernel receive filters for what the gateway consumes: GatewayCommand addressed to s.node_id
// (29-bit: from any source address, at any priority). Remote frames pass the filter on purpose,
// so the gateway can answer them with Malformed.
std::vector<can_filter> gateway_receive_filters(const IdScheme& s);

}  // namespace cgw::can
