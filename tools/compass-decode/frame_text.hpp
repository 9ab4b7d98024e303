// Human-readable text of one CAN frame under the native protocol, as compass-decode prints it:
//   "CompassHeading node=0  Heading=123.45 deg  ...  SensorState=Ok  Counter=17"
// Signals in catalog order, physical values with the decimals of their resolution and their
// unit, enumerations by VAL_ name, "NotAvailable" for the not-available raw value. Frames that are
// not native messages are described as such (the caller prints them raw).
#pragma once

#include <string>

#include <linux/can.h>

#include "can/candump_format.hpp"
#include "can/id_scheme.hpp"
#include "can/signal_codec.hpp"
#include "can/signal_spec.hpp"

namespace cgw::can {

struct DecodeOptions {
  IdScheme ids;          // base ID and frame format; ids.node_id used only with !any_node
  bool any_node = true;  // decode every node's messages (several gateways on one bus)
};

// One signal's value as printed: physical value with the decimals of its resolution and its unit,
// the VAL_ name of an enumeration, "NotAvailable", "out-of-range(raw N)".
std::string signal_text(const SignalSpec& s, const SignalValue& v);

std::string describe_frame(const can_frame& f, bool fd, const DecodeOptions& opt);

// One output line: the frame in candump -L syntax ("(ts) iface ID#DATA"), two spaces, the text.
std::string describe_record(const CandumpRecord& r, const DecodeOptions& opt);

}  // namespace cgw::can
