#include "tools/compass-decode/frame_text.hpp"

#include <cstdio>

#include "can/error_frame.hpp"
#include "can/message_catalog.hpp"
#include "can/number_text.hpp"
#include "can/signal_codec.hpp"

namespace cgw::can {
namespace {

constexpr bool is_addressed_pair(MessageKind k) noexcept {
  return k == MessageKind::gateway_command || k == MessageKind::gateway_command_ack;
}

// What an identifier is: a native message of a node, or (decoding every node, 29-bit) a command
// pair frame that cannot be told a command from an ack yet.
struct Identified {
  std::optional<IdentifiedId> id;
  bool undecided_pair = false;
};

Identified identify_for_text(canid_t can_id, const DecodeOptions& opt,
                             const std::bitset<256>* gateways) {
  if (!opt.any_node || !opt.ids.extended) return {identify(can_id, opt.ids)};
  // Decoding every node: the pair is a command when its destination is the gateway, an ack when
  // its source is; identify() tells them apart relative to one node, so ask for both.
  IdScheme to_destination = opt.ids;
  to_destination.node_id = static_cast<std::uint8_t>((can_id & CAN_EFF_MASK) >> 8);
  const auto as_command = identify(can_id, to_destination);
  if (!as_command || !is_addressed_pair(as_command->kind)) return {as_command};
  IdScheme to_source = opt.ids;
  to_source.node_id = static_cast<std::uint8_t>(can_id & 0xFFu);
  const auto as_ack = identify(can_id, to_source);
  const bool source_is_gateway = gateways != nullptr && (*gateways)[to_source.node_id];
  const bool destination_is_gateway = gateways != nullptr && (*gateways)[to_destination.node_id];
  // A gateway sends acks and never commands, so a known gateway at the source decides first.
  if (source_is_gateway && as_ack) return {as_ack};
  if (destination_is_gateway) return {as_command};
  return {std::nullopt, true};
}

// "node=0", or for the 29-bit pair "node=0 from=249" / "node=0 to=249".
std::string node_text(const IdentifiedId& id) {
  std::string out = "node=" + std::to_string(id.node_id);
  if (id.peer) {
    out += id.kind == MessageKind::gateway_command ? " from=" : " to=";
    out += std::to_string(*id.peer);
  }
  return out;
}

std::string describe(const can_frame& f, bool fd, const DecodeOptions& opt,
                     std::bitset<256>* gateways) {
  if (fd) return "CAN FD frame, not decoded (the native protocol is classic CAN)";
  if (const auto err = classify_error_frame(f)) return "ERRORFRAME " + describe(*err);
  const bool remote = (f.can_id & CAN_RTR_FLAG) != 0;
  const Identified found = identify_for_text(f.can_id & ~CAN_RTR_FLAG, opt, gateways);
  if (found.undecided_pair) {
    const unsigned source = f.can_id & 0xFFu;
    const unsigned destination = (f.can_id >> 8) & 0xFFu;
    char text[200];
    std::snprintf(text, sizeof text,
                  "Proprietary A from %u to %u: GatewayCommand to node %u or GatewayCommandAck of "
                  "node %u (no gateway seen at either address yet; --node-id names the gateway)",
                  source, destination, destination, source);
    return text;
  }
  const auto& id = found.id;
  if (remote) {
    if (!id) return "remote request (unknown ID)";
    return "remote request for " + std::string(message_spec(id->kind).name) + " " + node_text(*id);
  }
  if (!id || (!opt.any_node && id->node_id != opt.ids.node_id)) return "unknown ID";
  if (gateways != nullptr && opt.ids.extended && !is_addressed_pair(id->kind)) {
    (*gateways)[id->node_id] = true;
  }

  const MessageSpec& m = message_spec(id->kind);
  std::string out = std::string(m.name) + " " + node_text(*id);
  if (!has_layout_of(m, f)) {
    return out + "  malformed: " + std::to_string(f.len) + " data bytes, expected " +
           std::to_string(m.dlc);
  }
  const DecodedSignals d = decode_signals(m, f);
  for (std::size_t i = 0; i < d.count; ++i) {
    if (d.values[i].status == SignalStatus::absent) continue;  // another page's signal
    out += "  " + std::string(m.signals[i].name) + "=" + signal_text(m.signals[i], d.values[i]);
  }
  return out;
}

std::string record_text(const CandumpRecord& r, const std::string& text) {
  std::string out;
  if (!r.timestamp.empty()) out += "(" + std::string(r.timestamp) + ") ";
  out += std::string(r.interface) + " ";
  if (r.fd) {
    std::string id = format_log_frame(r.frame);
    out += id.substr(0, id.find('#')) + "##(" + std::to_string(r.frame.len) + " bytes)";
  } else {
    out += format_log_frame(r.frame);
  }
  out += "  " + text;
  return out;
}

}  // namespace

std::string signal_text(const SignalSpec& s, const SignalValue& v) {
  switch (v.status) {
    case SignalStatus::not_available:
      return std::string(kNotAvailableName);
    case SignalStatus::out_of_range:
      return "out-of-range(raw " + std::to_string(v.raw) + ")";
    case SignalStatus::absent:
      return "absent";
    case SignalStatus::valid:
      break;
  }
  if (s.value_name != nullptr) {
    const std::string_view name = s.value_name(v.raw);
    return name.empty() ? "unnamed(raw " + std::to_string(v.raw) + ")" : std::string(name);
  }
  std::string out = fixed_decimal(v.physical, decimals_for_step(s.scale));
  if (!s.unit.empty()) out += " " + std::string(s.unit);
  return out;
}

std::string describe_frame(const can_frame& f, bool fd, const DecodeOptions& opt) {
  return describe(f, fd, opt, nullptr);
}

std::string describe_record(const CandumpRecord& r, const DecodeOptions& opt) {
  return record_text(r, describe_frame(r.frame, r.fd, opt));
}

std::string NativeFrameText::describe_frame(const can_frame& f, bool fd) {
  return describe(f, fd, opt_, &gateways_);
}

std::string NativeFrameText::describe_record(const CandumpRecord& r) {
  return record_text(r, describe_frame(r.frame, r.fd));
}

}  // namespace cgw::can
