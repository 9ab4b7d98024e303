#include "can/j1939/j1939_dbc.hpp"

#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "can/dbc_writer.hpp"
#include "can/j1939/j1939_codec.hpp"

namespace cgw::can::j1939 {
namespace {

constexpr std::string_view kGatewayNode = "CompassGateway";
constexpr std::string_view kToolNode = "ServiceTool";
constexpr int kJ1939PgIndex = 3;  // of "StandardCAN","ExtendedCAN","reserved","J1939PG"

// "128 (0x80)"
std::string address_text(unsigned a) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%u (0x%02X)", a, a);
  return buf;
}

// The generic writer knows nothing of J1939; its text is amended at fixed anchors. A missing
// anchor means the writer changed: fail loudly (the DBC tests and the build's dbc-check run this).
void replace_once(std::string& text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) {
    throw std::logic_error("j1939_dbc_text: the DBC writer no longer writes '" + std::string(from) +
                           "'");
  }
  text.replace(at, from.size(), to);
}
void insert_after(std::string& text, std::string_view anchor, std::string_view line) {
  replace_once(text, anchor, std::string(anchor) + std::string(line));
}

}  // namespace

canid_t j1939_dbc_can_id(const J1939MessageSpec& m, std::uint8_t gateway_address,
                         std::uint8_t tool_address) noexcept {
  return to_can_id(id_for(m, gateway_address, tool_address));
}

std::string j1939_dbc_text(std::uint8_t gateway_address, std::uint8_t tool_address) {
  if (gateway_address == tool_address) {
    throw std::invalid_argument(
        "j1939_dbc_text: the gateway and the tool need different addresses");
  }
  const std::string gw = address_text(gateway_address);
  const std::string tool = address_text(tool_address);

  DbcDocument doc;
  doc.version = "compass-gateway J1939 profile " + std::string(kProtocolVersion);
  doc.nodes = {
      {kGatewayNode, "The compass gateway (compass-gateway daemon), source address " + gw + "."},
      {kToolNode,
       "A service tool or controller that commands calibrations, address " + tool + "."}};
  doc.comment =
      "compass-gateway J1939 profile, generated from the C++ catalog "
      "(can/j1939/j1939_catalog.hpp) by compass-decode --profile j1939 --print-dbc; do not edit. "
      "29-bit J1939 identifiers (VFrameFormat J1939PG) of the gateway at source address " +
      gw + " and the service tool at " + tool +
      " (J1939-aware tools match broadcast PGNs from any source; others match whole "
      "identifiers: generate another DBC for other addresses). Standard PGNs 65256 and 61459 "
      "follow SAE J1939-71 (SPN attribute per parameter); their 1- and 2-byte parameters reserve "
      "the top of the raw range: 0xFB-0xFD / 0xFB00-0xFDFF reserved, 0xFE / 0xFExx error, 0xFF / "
      "0xFFxx not available. The native messages travel unchanged (8 bytes, no header) on "
      "Proprietary B PGNs 0xFF40 + slot and, addressed, on Proprietary A 61184 (0xEF00): "
      "GatewayCommand to the gateway, GatewayCommandAck to the tool that sent the command. DM1 "
      "(65226) and DM2 (65227) are not described: their length varies with the number of DTCs "
      "(2 lamp bytes + 4 per DTC, through the transport protocol beyond one DTC), which a DBC "
      "cannot express. Multi-byte signals are little-endian; unused bits are 1.";
  doc.extended_by_default = true;

  for (const J1939MessageSpec& m : kJ1939Catalog) {
    const canid_t id = j1939_dbc_can_id(m, gateway_address, tool_address);
    char pgn[112];
    std::snprintf(pgn, sizeof pgn, " PGN %u (0x%04X), priority %u, CAN ID 0x%08X.",
                  static_cast<unsigned>(m.pgn), static_cast<unsigned>(m.pgn),
                  static_cast<unsigned>(m.priority), static_cast<unsigned>(id & CAN_EFF_MASK));
    const Sender sender = sender_of(m.direction);
    doc.messages.push_back({.can_id = id,
                            .name = m.name,
                            .dlc = kJ1939Dlc,
                            .transmitter = sender == Sender::gateway ? kGatewayNode : kToolNode,
                            .receiver = sender == Sender::gateway ? kToolNode : kGatewayNode,
                            .cycle_time_ms = m.cycle_time_ms,
                            .fast_cycle_time_ms = m.fast_cycle_time_ms,
                            .comment = std::string(m.comment) + pgn,
                            .signals = m.signals});
  }
  std::string text = dbc_text(doc);

  // J1939: the protocol, the frame format, the SPNs.
  insert_after(text, "BA_DEF_  \"BusType\" STRING ;\n", "BA_DEF_  \"ProtocolType\" STRING ;\n");
  replace_once(text, "\"VFrameFormat\" ENUM  \"StandardCAN\",\"ExtendedCAN\";",
               "\"VFrameFormat\" ENUM  \"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"J1939PG\";");
  insert_after(text, "BA_DEF_ SG_  \"GenSigStartValue\" INT -2147483648 2147483647;\n",
               "BA_DEF_ SG_  \"SPN\" INT 0 524287;\n");
  insert_after(text, "BA_DEF_DEF_  \"BusType\" \"CAN\";\n",
               "BA_DEF_DEF_  \"ProtocolType\" \"\";\n");
  replace_once(text, "BA_DEF_DEF_  \"VFrameFormat\" \"ExtendedCAN\";",
               "BA_DEF_DEF_  \"VFrameFormat\" \"J1939PG\";");
  insert_after(text, "BA_DEF_DEF_  \"GenSigStartValue\" 0;\n", "BA_DEF_DEF_  \"SPN\" 0;\n");
  insert_after(text, "BA_ \"BusType\" \"CAN\";\n", "BA_ \"ProtocolType\" \"J1939\";\n");
  std::string spns;
  for (const J1939MessageSpec& m : kJ1939Catalog) {
    const std::string id =
        std::to_string(dbc_message_id(j1939_dbc_can_id(m, gateway_address, tool_address)));
    replace_once(text, "BA_ \"VFrameFormat\" BO_ " + id + " 1;",
                 "BA_ \"VFrameFormat\" BO_ " + id + " " + std::to_string(kJ1939PgIndex) + ";");
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      if (spn_of(m, i) == 0) continue;
      spns += "BA_ \"SPN\" SG_ " + id + " " + std::string(m.signals[i].name) + " " +
              std::to_string(spn_of(m, i)) + ";\n";
    }
  }
  replace_once(text, "\nVAL_ ", "\n" + spns + "VAL_ ");
  return text;
}

}  // namespace cgw::can::j1939
