// Human-readable text of one CAN frame under the native protocol, as compass-decode prints it:
//   "CompassHeading node=0  Heading=123.45 deg  ...  SensorState=Ok  Counter=17"
//   "GatewayCommand node=0 from=249  Opcode=RequestStatus  Sequence=1  Argument=0"   (29-bit)
// Signals in catalog order, physical values with the decimals of their resolution and their
// unit, enumerations by VAL_ name, "NotAvailable" for the not-available raw value. Frames that are
// not native messages are described as such (the caller prints them raw).
//
// 29-bit command pair (J1939 Proprietary A, can/id_scheme.hpp): a frame between two addresses is
// a GatewayCommand to the gateway or a GatewayCommandAck from it. With --node-id that node is the
// gateway; decoding every node, NativeFrameText learns the gateways from the stream (the sources
// of native broadcast messages) and a pair frame between two addresses neither of which was seen
// as a gateway yet is named as either, undecoded.
#pragma once

#include <bitset>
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

// Stateless: a 29-bit pair frame of an unknown node (decoding every node) stays undecided.
std::string describe_frame(const can_frame& f, bool fd, const DecodeOptions& opt);

// One output line: the frame in candump -L syntax ("(ts) iface ID#DATA"), two spaces, the text.
std::string describe_record(const CandumpRecord& r, const DecodeOptions& opt);

// The decoder of one input stream: as above, plus the gateways learned from it (one object per
// stream).
class NativeFrameText {
 public:
  explicit NativeFrameText(DecodeOptions opt) : opt_(opt) {}

  std::string describe_frame(const can_frame& f, bool fd);
  std::string describe_record(const CandumpRecord& r);

 private:
  DecodeOptions opt_;
  std::bitset<256> gateways_;  // source addresses seen sending native broadcast messages
};

}  // namespace cgw::can
