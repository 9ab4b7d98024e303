#include "can/nmea2000/n2k_dbc.hpp"

#include <cstdio>
#include <vector>

#include "can/dbc_writer.hpp"

namespace cgw::can::n2k {
namespace {

constexpr std::string_view kGatewayNode = "CompassGateway";
constexpr std::string_view kToolNode = "ServiceTool";

// "35 (0x23)"
std::string address_text(unsigned a) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%u (0x%02X)", a, a);
  return buf;
}

}  // namespace

canid_t n2k_dbc_can_id(const N2kMessageSpec& m, std::uint8_t gateway_address,
                       std::uint8_t tool_address) noexcept {
  N2kId id{.priority = m.priority, .pgn = m.pgn, .source = gateway_address};
  switch (m.direction) {
    case N2kDirection::broadcast:
      break;
    case N2kDirection::to_gateway:
      id.source = tool_address;
      id.destination = gateway_address;
      break;
    case N2kDirection::to_tool:
      id.destination = tool_address;
      break;
  }
  return to_can_id(id);
}

std::string n2k_dbc_text(std::uint8_t gateway_address, std::uint8_t tool_address,
                         std::uint16_t manufacturer_code) {
  const std::string gw = address_text(gateway_address);
  const std::string tool = address_text(tool_address);
  const std::string mfr = std::to_string(manufacturer_code);

  DbcDocument doc;
  doc.version = "compass-gateway NMEA 2000 profile " + std::string(kProtocolVersion);
  doc.nodes = {
      {kGatewayNode, "The compass gateway (compass-gateway daemon), source address " + gw + "."},
      {kToolNode,
       "A service tool or controller that commands calibrations, address " + tool + "."}};
  doc.comment =
      "compass-gateway NMEA 2000 profile, generated from the C++ catalog "
      "(can/nmea2000/n2k_catalog.hpp) by compass-decode --profile nmea2000 --print-dbc; do not "
      "edit. 29-bit ISO 11783 identifiers of the gateway at source address " +
      gw + " and the service tool at " + tool +
      " (a DBC matches whole identifiers, so frames of other addresses are not decoded; "
      "generate another DBC for other addresses). Proprietary PGNs carry manufacturer code " +
      mfr +
      " (2046 is an unregistered placeholder; a commercial product needs its own code from the "
      "NMEA) and industry code 4 (Marine); a frame of such a PGN with another code is another "
      "maker's message. Fast-packet PGNs (126996 Product Information, 126464 PGN List) cannot "
      "be described in a DBC, which has no way to reassemble multi-frame messages; network "
      "management PGNs (59392, 59904, 60928, 126993) are left out. Standard PGNs follow canboat's "
      "PGN database. Multi-byte signals are little-endian; reserved bits are 1.";
  doc.extended_by_default = true;

  // The proprietary messages get ManufacturerCode limited to this DBC's code.
  std::vector<std::vector<SignalSpec>> signals;
  signals.reserve(kN2kCatalog.size());
  for (const N2kMessageSpec& m : kN2kCatalog) {
    if (!m.in_dbc) continue;
    std::vector<SignalSpec> s(m.signals.begin(), m.signals.end());
    if (m.proprietary) {
      s[0].minimum = manufacturer_code;
      s[0].maximum = manufacturer_code;
    }
    signals.push_back(std::move(s));
  }
  std::size_t i = 0;
  for (const N2kMessageSpec& m : kN2kCatalog) {
    if (!m.in_dbc) continue;
    const canid_t id = n2k_dbc_can_id(m, gateway_address, tool_address);
    char pgn[96];
    std::snprintf(pgn, sizeof pgn, " PGN %u, priority %u, CAN ID 0x%08X.",
                  static_cast<unsigned>(m.pgn), static_cast<unsigned>(m.priority),
                  static_cast<unsigned>(id & CAN_EFF_MASK));
    std::string comment = std::string(m.comment) + pgn;
    if (m.proprietary) comment += " Decode only when ManufacturerCode is " + mfr + ".";
    doc.messages.push_back({.can_id = id,
                            .name = m.name,
                            .dlc = m.dlc,
                            .transmitter = m.sender == Sender::gateway ? kGatewayNode : kToolNode,
                            .receiver = m.sender == Sender::gateway ? kToolNode : kGatewayNode,
                            .cycle_time_ms = m.cycle_time_ms,
                            .fast_cycle_time_ms = m.fast_cycle_time_ms,
                            .comment = std::move(comment),
                            .signals = signals[i++]});
  }
  return dbc_text(doc);
}

}  // namespace cgw::can::n2k
