#include "tools/compass-decode/frame_text.hpp"

#include "can/error_frame.hpp"
#include "can/message_catalog.hpp"
#include "can/number_text.hpp"
#include "can/signal_codec.hpp"

namespace cgw::can {

std::string signal_text(const SignalSpec& s, const SignalValue& v) {
  switch (v.status) {
    case SignalStatus::not_available:
      return std::string(kNotAvailableName);
    case SignalStatus::out_of_range:
      return "out-of-range(raw " + std::to_string(v.raw) + ")";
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
  if (fd) return "CAN FD frame, not decoded (the native protocol is classic CAN)";
  if (const auto err = classify_error_frame(f)) return "ERRORFRAME " + describe(*err);
  if ((f.can_id & CAN_RTR_FLAG) != 0) {
    if (const auto id = identify(f.can_id & ~CAN_RTR_FLAG, opt.ids)) {
      return "remote request for " + std::string(message_spec(id->kind).name) +
             " node=" + std::to_string(id->node_id);
    }
    return "remote request (unknown ID)";
  }
  const auto id = identify(f.can_id, opt.ids);
  if (!id || (!opt.any_node && id->node_id != opt.ids.node_id)) return "unknown ID";

  const MessageSpec& m = message_spec(id->kind);
  std::string out = std::string(m.name) + " node=" + std::to_string(id->node_id);
  if (!has_layout_of(m, f)) {
    return out + "  malformed: " + std::to_string(f.len) + " data bytes, expected " +
           std::to_string(m.dlc);
  }
  const DecodedSignals d = decode_signals(m, f);
  for (std::size_t i = 0; i < d.count; ++i) {
    out += "  " + std::string(m.signals[i].name) + "=" + signal_text(m.signals[i], d.values[i]);
  }
  return out;
}

std::string describe_record(const CandumpRecord& r, const DecodeOptions& opt) {
  std::string out;
  if (!r.timestamp.empty()) out += "(" + std::string(r.timestamp) + ") ";
  out += std::string(r.interface) + " ";
  if (r.fd) {
    std::string id = format_log_frame(r.frame);
    out += id.substr(0, id.find('#')) + "##(" + std::to_string(r.frame.len) + " bytes)";
  } else {
    out += format_log_frame(r.frame);
  }
  out += "  " + describe_frame(r.frame, r.fd, opt);
  return out;
}

}  // namespace cgw::can
