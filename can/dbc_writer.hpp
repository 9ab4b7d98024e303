// Writes message tables as DBC text (Vector DBC format, as read by CANdb++, canmatrix, cantools).
// The shipped dbc/compass_gateway.dbc is dbc_text() of the native catalog
// (can/message_catalog.hpp) under the default scheme; a test and the build compare the two, so the
// file cannot drift from the encoder. Other profiles (the NMEA 2000 one, can/nmea2000/n2k_dbc.hpp)
// describe their own table as a DbcDocument and use the same writer.
//
// Besides the signals it writes: CM_ for every node, message and signal (each signal's comment
// ends with its range, out-of-range rule and not-available raw value); GenMsgCycleTime (and
// GenMsgCycleTimeFast) per message; VFrameFormat; GenSigStartValue = the not-available raw value
// (what a receiver should assume before the first frame); VAL_ tables from the wire enums, plus
// the not-available raw value named "NotAvailable" on every signal that has one. (A cumulative
// counter has none: its comment says so, it has no NotAvailable entry and starts at the
// GenSigStartValue default, 0.) Signals are little-endian (Intel, @1); physical values are in
// each signal's unit.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <linux/can.h>

#include "can/id_scheme.hpp"
#include "can/signal_spec.hpp"

namespace cgw::can {

// The native protocol's DBC (nodes CompassGateway and ServiceTool). 29-bit IDs: the command pair
// between the node and the tool at `tool_address` (a DBC matches whole identifiers).
std::string dbc_text(const IdScheme& ids, std::uint8_t tool_address = kDefaultToolAddress);

// The DBC's identifier of a frame ID: CAN_EFF_FLAG stays as bit 31 (the DBC convention).
std::uint32_t dbc_message_id(canid_t id) noexcept;

// ---- The generic writer behind dbc_text() ----------------------------------------------------

struct DbcNode {
  std::string_view name;
  std::string comment;
};

struct DbcMessage {
  canid_t can_id = 0;  // kernel form: CAN_EFF_FLAG set for 29-bit identifiers
  std::string_view name;
  std::uint8_t dlc = 8;
  std::string_view transmitter;          // a DbcNode name
  std::string_view receiver;             // a DbcNode name, the receiver of every signal
  std::uint32_t cycle_time_ms = 0;       // GenMsgCycleTime; 0 = events only (attribute left out)
  std::uint32_t fast_cycle_time_ms = 0;  // GenMsgCycleTimeFast; 0 = none
  std::string comment;                   // the message's CM_ BO_, complete
  std::span<const SignalSpec> signals;   // must outlive the call
};

struct DbcDocument {
  std::string version;               // the VERSION line's text
  std::vector<DbcNode> nodes;        // BU_ and their CM_ BU_
  std::string comment;               // the network's CM_
  bool extended_by_default = false;  // BA_DEF_DEF_ of VFrameFormat
  std::vector<DbcMessage> messages;  // in file order
};

std::string dbc_text(const DbcDocument& doc);

}  // namespace cgw::can
