#include "can/dbc_writer.hpp"

#include <charconv>
#include <cstdio>
#include <string_view>

#include "can/message_catalog.hpp"
#include "can/number_text.hpp"
#include "can/signal_codec.hpp"

namespace cgw::can {
namespace {

constexpr std::string_view kGatewayNode = "CompassGateway";
constexpr std::string_view kToolNode = "ServiceTool";

std::string_view sender_node(Sender s) {
  return s == Sender::gateway ? kGatewayNode : kToolNode;
}
std::string_view receiver_node(Sender s) {
  return s == Sender::gateway ? kToolNode : kGatewayNode;
}

std::string hex_raw(std::int64_t raw) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(raw));
  return buf;
}

// The rule of the signal's comment that the catalog does not spell out itself.
std::string signal_rules(const SignalSpec& s) {
  std::string out;
  if (s.value_name == nullptr) {
    const RawRange r = valid_raw_range(s);
    out += " Range " + shortest_decimal(s.minimum) + " to " + shortest_decimal(s.maximum);
    if (!s.unit.empty()) out += " " + std::string(s.unit);
    out += ", resolution " + shortest_decimal(s.scale) + ".";
    switch (s.out_of_range) {
      case OutOfRange::not_available:
        out += " A value outside the range is sent as not available.";
        break;
      case OutOfRange::saturate:
        out += " A value outside the range is sent as the nearest limit.";
        break;
      case OutOfRange::wrap: {
        const double span = static_cast<double>(r.max - r.min + 1) * s.scale;
        out += " Values wrap around modulo " + shortest_decimal(span) + ".";
        break;
      }
    }
  }
  if (!s.has_not_available) {
    // No "Not available: raw" phrase: tools read the not-available value from it.
    return out + " No not-available value: every raw value is a count.";
  }
  out += " Not available: raw " + std::to_string(s.not_available_raw) + " (" +
         hex_raw(s.not_available_raw) + ").";
  return out;
}

void append_values(std::string& out, std::uint32_t id, const SignalSpec& s) {
  std::string entries;
  if (s.value_name != nullptr) {
    const RawRange r = valid_raw_range(s);
    for (std::int64_t raw = r.min; raw <= r.max; ++raw) {
      const std::string_view name = s.value_name(raw);
      if (!name.empty()) entries += " " + std::to_string(raw) + " \"" + std::string(name) + "\"";
    }
  }
  if (s.has_not_available) {
    entries +=
        " " + std::to_string(s.not_available_raw) + " \"" + std::string(kNotAvailableName) + "\"";
  }
  if (entries.empty()) return;  // a VAL_ line without values is not valid DBC
  out += "VAL_ " + std::to_string(id) + " " + std::string(s.name) + entries + " ;\n";
}

// " M" for the multiplexor, " mN" for a signal of page N, "" for the others (DBC simple
// multiplexing).
std::string multiplex_indicator(const SignalSpec& s) {
  if (s.multiplexor) return " M";
  if (s.page >= 0) return " m" + std::to_string(s.page);
  return {};
}

}  // namespace

std::uint32_t dbc_message_id(canid_t id) noexcept {
  if ((id & CAN_EFF_FLAG) != 0) return (id & CAN_EFF_MASK) | 0x80000000u;
  return id & CAN_SFF_MASK;
}

std::string dbc_text(const DbcDocument& doc) {
  std::string out;
  out += "VERSION \"" + doc.version + "\"\n\n\n";
  out +=
      "NS_ :\n\tNS_DESC_\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\tSIG_VALTYPE_\n\n"
      "BS_:\n\n";
  out += "BU_:";
  for (const DbcNode& n : doc.nodes)
    out += " " + std::string(n.name);
  out += "\n\n";

  for (const DbcMessage& m : doc.messages) {
    const std::uint32_t id = dbc_message_id(m.can_id);
    out += "BO_ " + std::to_string(id) + " " + std::string(m.name) + ": " + std::to_string(m.dlc) +
           " " + std::string(m.transmitter) + "\n";
    for (const SignalSpec& s : m.signals) {
      out += " SG_ " + std::string(s.name) + multiplex_indicator(s) + " : " +
             std::to_string(s.start_bit) + "|" + std::to_string(s.length) + "@1" +
             (s.is_signed ? "-" : "+") + " (" + shortest_decimal(s.scale) + "," +
             shortest_decimal(s.offset) + ") [" + shortest_decimal(s.minimum) + "|" +
             shortest_decimal(s.maximum) + "] \"" + std::string(s.unit) + "\" " +
             std::string(m.receiver) + "\n";
    }
    out += "\n";
  }

  out += "CM_ \"" + doc.comment + "\";\n";
  for (const DbcNode& n : doc.nodes)
    out += "CM_ BU_ " + std::string(n.name) + " \"" + n.comment + "\";\n";
  for (const DbcMessage& m : doc.messages) {
    const std::string id = std::to_string(dbc_message_id(m.can_id));
    out += "CM_ BO_ " + id + " \"" + m.comment + "\";\n";
    for (const SignalSpec& s : m.signals) {
      out += "CM_ SG_ " + id + " " + std::string(s.name) + " \"" + std::string(s.comment) +
             signal_rules(s) + "\";\n";
    }
  }

  out +=
      "BA_DEF_  \"BusType\" STRING ;\n"
      "BA_DEF_ BO_  \"GenMsgCycleTime\" INT 0 65535;\n"
      "BA_DEF_ BO_  \"GenMsgCycleTimeFast\" INT 0 65535;\n"
      "BA_DEF_ BO_  \"VFrameFormat\" ENUM  \"StandardCAN\",\"ExtendedCAN\";\n"
      "BA_DEF_ SG_  \"GenSigStartValue\" INT -2147483648 2147483647;\n"
      "BA_DEF_DEF_  \"BusType\" \"CAN\";\n"
      "BA_DEF_DEF_  \"GenMsgCycleTime\" 0;\n"
      "BA_DEF_DEF_  \"GenMsgCycleTimeFast\" 0;\n";
  out += doc.extended_by_default ? "BA_DEF_DEF_  \"VFrameFormat\" \"ExtendedCAN\";\n"
                                 : "BA_DEF_DEF_  \"VFrameFormat\" \"StandardCAN\";\n";
  out +=
      "BA_DEF_DEF_  \"GenSigStartValue\" 0;\n"
      "BA_ \"BusType\" \"CAN\";\n";
  for (const DbcMessage& m : doc.messages) {
    const std::string id = std::to_string(dbc_message_id(m.can_id));
    if (m.cycle_time_ms != 0) {
      out += "BA_ \"GenMsgCycleTime\" BO_ " + id + " " + std::to_string(m.cycle_time_ms) + ";\n";
    }
    if (m.fast_cycle_time_ms != 0) {
      out += "BA_ \"GenMsgCycleTimeFast\" BO_ " + id + " " + std::to_string(m.fast_cycle_time_ms) +
             ";\n";
    }
    out += "BA_ \"VFrameFormat\" BO_ " + id + ((m.can_id & CAN_EFF_FLAG) != 0 ? " 1;\n" : " 0;\n");
  }
  for (const DbcMessage& m : doc.messages) {
    const std::string id = std::to_string(dbc_message_id(m.can_id));
    for (const SignalSpec& s : m.signals) {
      // A counter without a not-available value starts at the attribute's default, 0.
      if (!s.has_not_available) continue;
      out += "BA_ \"GenSigStartValue\" SG_ " + id + " " + std::string(s.name) + " " +
             std::to_string(s.not_available_raw) + ";\n";
    }
  }
  for (const DbcMessage& m : doc.messages) {
    const std::uint32_t id = dbc_message_id(m.can_id);
    for (const SignalSpec& s : m.signals)
      append_values(out, id, s);
  }
  return out;
}

std::string dbc_text(const IdScheme& ids, std::uint8_t tool_address) {
  DbcDocument doc;
  doc.version = "compass-gateway native protocol " + std::string(kProtocolVersion);
  doc.nodes = {{kGatewayNode, "The compass gateway (compass-gateway daemon)."},
               {kToolNode, "A service tool or controller that commands calibrations."}};
  char scheme[400];
  if (ids.extended) {
    std::snprintf(scheme, sizeof scheme,
                  "Extended (29-bit) identifiers, base 0x%X, node id %u: id = base + slot * "
                  "0x100 + node (J1939 Proprietary B, source address = node), except "
                  "GatewayCommand and GatewayCommandAck, addressed on J1939 Proprietary A (PGN "
                  "61184 = 0xEF00) between the node and the service tool, here at address %u: "
                  "the gateway takes commands from any source address and acks to the sender.",
                  ids.base_id, static_cast<unsigned>(ids.node_id),
                  static_cast<unsigned>(tool_address));
  } else {
    std::snprintf(scheme, sizeof scheme,
                  "Standard (11-bit) identifiers, base 0x%X, node id %u: id = base + slot * "
                  "0x10 + node.",
                  ids.base_id, static_cast<unsigned>(ids.node_id));
  }
  doc.comment =
      "compass-gateway native CAN protocol, generated from the C++ message catalog "
      "(can/message_catalog.hpp) by compass-decode --print-dbc; do not edit. " +
      std::string(scheme) + " Multi-byte signals are little-endian; unused bits are 1.";
  doc.extended_by_default = false;
  for (const MessageSpec& m : kMessageCatalog) {
    doc.messages.push_back({.can_id = can_id(m.kind, ids, tool_address),
                            .name = m.name,
                            .dlc = m.dlc,
                            .transmitter = sender_node(m.sender),
                            .receiver = receiver_node(m.sender),
                            .cycle_time_ms = m.cycle_time_ms,
                            .fast_cycle_time_ms = m.fast_cycle_time_ms,
                            .comment = std::string(m.comment) + " Slot " +
                                       std::to_string(static_cast<unsigned>(m.kind)) + ".",
                            .signals = m.signals});
  }
  return dbc_text(doc);
}

}  // namespace cgw::can
