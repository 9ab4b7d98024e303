#include "tools/compass-decode/j1939_frame_text.hpp"

#include <cstdio>

#include "can/error_frame.hpp"
#include "can/j1939/diagnostics.hpp"
#include "can/j1939/j1939_catalog.hpp"
#include "can/j1939/j1939_codec.hpp"
#include "tools/compass-decode/frame_text.hpp"

namespace cgw::can {
namespace {

using j1939::J1939Id;
using j1939::J1939MessageSpec;

std::string addresses(const J1939Id& id) {
  return " pgn=" + std::to_string(id.pgn) + " src=" + std::to_string(id.source) +
         " dst=" + std::to_string(id.destination);
}

std::string header(std::string_view name, const J1939Id& id) {
  std::string out(name);
  if (!out.empty()) out += " ";
  return out + addresses(id).substr(1) + " prio=" + std::to_string(id.priority);
}

// As the native text, plus J1939-71's error and reserved values of a numeric parameter.
std::string parameter_text(const J1939MessageSpec& m, std::size_t i, const SignalValue& v) {
  const SignalSpec& s = m.signals[i];
  if (v.status == SignalStatus::out_of_range && j1939::is_numeric_parameter(m, i)) {
    switch (j1939::parameter_range(s.length, static_cast<std::uint64_t>(v.raw))) {
      case j1939::ParameterRange::error:
        return "Error";
      case j1939::ParameterRange::reserved:
        return "reserved(raw " + std::to_string(v.raw) + ")";
      case j1939::ParameterRange::valid:
      case j1939::ParameterRange::not_available:
        break;
    }
  }
  return signal_text(s, v);
}

std::string signals_text(const J1939MessageSpec& m, std::span<const std::uint8_t> payload) {
  std::string out;
  const DecodedSignals d = j1939::decode_signals(m, payload);
  for (std::size_t i = 0; i < d.count; ++i) {
    if (d.values[i].status == SignalStatus::absent) continue;  // another page's signal
    out += "  " + std::string(m.signals[i].name) + "=" + parameter_text(m, i, d.values[i]);
  }
  return out;
}

std::string lamp_text(j1939::Lamp l) {
  const std::string_view name = j1939::wire_name(l);
  return name.empty() ? "reserved(raw " + std::to_string(static_cast<unsigned>(l)) + ")"
                      : std::string(name);
}

std::string dm_text(std::uint32_t pgn, std::span<const std::uint8_t> payload) {
  const auto dm = j1939::decode_dm(payload);
  if (!dm) {
    const std::size_t n = payload.size();
    if (n == 8 || (n > 8 && (n - 2) % 4 == 0)) {
      return "  a DTC with SPN conversion method 1 (obsolete layout), not decoded";
    }
    return "  malformed: " + std::to_string(n) + " data bytes, expected 8 or 2 + 4 per DTC";
  }
  std::string out = "  MIL=" + lamp_text(dm->lamps.mil) +
                    "  RedStopLamp=" + lamp_text(dm->lamps.red_stop) +
                    "  AmberWarningLamp=" + lamp_text(dm->lamps.amber_warning) +
                    "  ProtectLamp=" + lamp_text(dm->lamps.protect);
  const auto dtcs = dm->active();
  if (dtcs.empty()) {
    return out + (pgn == j1939::kPgnDm1 ? "  no active DTC" : "  no previously active DTC");
  }
  for (std::size_t i = 0; i < dtcs.size(); ++i) {
    const j1939::Dtc& d = dtcs[i];
    out += "  DTC" + std::to_string(i + 1) + " SPN=" + std::to_string(d.spn) +
           " FMI=" + std::to_string(d.fmi) + " OC=" +
           (d.occurrence_count == j1939::kOccurrenceCountNotAvailable
                ? std::string(kNotAvailableName)
                : std::to_string(d.occurrence_count));
  }
  return out;
}

std::string_view tp_control_name(std::uint8_t control) {
  switch (control) {
    case j1939::kTpControlRts:
      return "RTS";
    case j1939::kTpControlCts:
      return "CTS";
    case j1939::kTpControlEndOfMessageAck:
      return "EndOfMsgAck";
    case j1939::kTpControlBam:
      return "BAM";
    case j1939::kTpControlAbort:
      return "Abort";
    default:
      return {};
  }
}

}  // namespace

// The text after the header of a whole message (single frame or reassembled).
std::string J1939FrameText::describe_payload(const J1939Id& id,
                                             std::span<const std::uint8_t> payload) {
  if (id.pgn == j1939::kPgnDm1 || id.pgn == j1939::kPgnDm2) {
    return header(id.pgn == j1939::kPgnDm1 ? "DM1" : "DM2", id) + dm_text(id.pgn, payload);
  }
  if (id.pgn == j1939::kPgnRequest) {
    if (payload.size() < 3) return header("Request", id) + "  malformed: under 3 data bytes";
    const std::uint32_t pgn = std::uint32_t{payload[0]} | std::uint32_t{payload[1]} << 8 |
                              (std::uint32_t{payload[2]} & 0x3u) << 16;
    return header("Request", id) + "  PGN=" + std::to_string(pgn);
  }
  if (id.pgn == j1939::kPgnAddressClaimed) {
    if (payload.size() != 8) return header("AddressClaimed", id) + "  malformed: not 8 bytes";
    std::uint64_t name = 0;
    for (std::size_t i = 0; i < 8; ++i)
      name |= std::uint64_t{payload[i]} << (8 * i);
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%016llX", static_cast<unsigned long long>(name));
    return header("AddressClaimed", id) + "  Name=" + buf;
  }
  if (const J1939MessageSpec* m = j1939::identify(id, opt_.gateway_address)) {
    if (!j1939::accepts_length(*m, payload.size())) {
      return header(m->name, id) + "  malformed: " + std::to_string(payload.size()) +
             " data bytes, expected 8";
    }
    return header(m->name, id) + signals_text(*m, payload);
  }
  if (id.pgn == j1939::kPgnProprietaryA) {
    return header("", id) + "  proprietary A, neither to nor from the gateway address " +
           std::to_string(opt_.gateway_address) + " (see --gateway-address)";
  }
  if (j1939::is_proprietary_b(id.pgn)) {
    for (const J1939MessageSpec& m : j1939::kJ1939Catalog) {
      if (m.pgn == id.pgn) {
        return header("", id) + "  proprietary B " + std::string(m.name) +
               "'s PGN, but not from the gateway address " + std::to_string(opt_.gateway_address) +
               " (see --gateway-address)";
      }
    }
    return header("", id) + "  proprietary B, not a compass-gateway message";
  }
  return header("", id) + "  unknown PGN";
}

std::string J1939FrameText::describe_transport(const J1939Id& id,
                                               std::span<const std::uint8_t> payload) {
  using Kind = j1939::BamAssembler::Step::Kind;
  const bool cm = id.pgn == j1939::kPgnTpConnectionManagement;
  if (id.destination != j1939::kGlobalAddress) {
    if (!cm) return header("TP.DT", id) + "  connection-mode packet, not reassembled";
    const auto c = j1939::parse_tp_cm(payload);
    if (!c) return header("TP.CM", id) + "  malformed: not 8 data bytes";
    const std::string_view name = tp_control_name(c->control);
    return header("TP.CM", id) + "  " +
           (name.empty() ? "control " + std::to_string(c->control) : std::string(name)) +
           " of pgn " + std::to_string(c->pgn) + ", connection mode, not reassembled";
  }
  const j1939::BamAssembler::Step step = cm ? bam_.on_connection_management(id.source, payload)
                                            : bam_.on_data_transfer(id.source, payload);
  std::string out = header(cm ? "TP.CM" : "TP.DT", id) + "  ";
  switch (step.kind) {
    case Kind::started:
      out += "BAM of pgn " + std::to_string(step.pgn) + ", " + std::to_string(step.size) +
             " bytes in " + std::to_string(step.packets) + " packets";
      if (!step.note.empty()) out += " (" + std::string(step.note) + ")";
      return out;
    case Kind::packet:
      return out + "packet " + std::to_string(step.sequence) + "/" + std::to_string(step.packets) +
             " of pgn " + std::to_string(step.pgn);
    case Kind::completed: {
      const J1939Id whole{.priority = id.priority, .pgn = step.pgn, .source = id.source};
      return out + "packet " + std::to_string(step.sequence) + "/" + std::to_string(step.packets) +
             ", complete (" + std::to_string(step.size) +
             " bytes):  " + describe_payload(whole, step.payload);
    }
    case Kind::ignored:
      break;
  }
  if (cm && !payload.empty() && payload[0] != j1939::kTpControlBam) {
    const std::string_view name = tp_control_name(payload[0]);
    return out + (name.empty() ? "control " + std::to_string(payload[0]) : std::string(name)) +
           " to global, not a BAM";
  }
  return out + std::string(step.note);
}

std::string J1939FrameText::describe_frame(const can_frame& f, bool fd) {
  if (fd) return "CAN FD frame, not decoded (J1939 is classic CAN)";
  if (const auto err = classify_error_frame(f)) return "ERRORFRAME " + describe(*err);
  if ((f.can_id & CAN_EFF_FLAG) == 0) return "standard (11-bit) ID, not J1939";
  if ((f.can_id & CAN_RTR_FLAG) != 0) return "remote request, not used by J1939";
  const auto id = j1939::parse_can_id(f.can_id);
  if (!id) return "unknown ID";
  const std::span<const std::uint8_t> payload(f.data, f.len < CAN_MAX_DLEN ? f.len : CAN_MAX_DLEN);
  if (id->pgn == j1939::kPgnTpConnectionManagement || id->pgn == j1939::kPgnTpDataTransfer) {
    return describe_transport(*id, payload);
  }
  return describe_payload(*id, payload);
}

std::string J1939FrameText::describe_record(const CandumpRecord& r) {
  std::string out;
  if (!r.timestamp.empty()) out += "(" + std::string(r.timestamp) + ") ";
  out += std::string(r.interface) + " ";
  if (r.fd) {
    std::string id = format_log_frame(r.frame);
    out += id.substr(0, id.find('#')) + "##(" + std::to_string(r.frame.len) + " bytes)";
  } else {
    out += format_log_frame(r.frame);
  }
  out += "  " + describe_frame(r.frame, r.fd);
  return out;
}

}  // namespace cgw::can
