// Human-readable text of frames under the J1939 profile, as compass-decode --profile j1939
// prints them:
//   "VehicleDirectionSpeed pgn=65256 src=128 dst=255 prio=6  CompassBearing=90.0000000 deg  ..."
// Signals of the J1939 catalog (can/j1939/j1939_catalog.hpp) with the decimals of their
// resolution and their unit, enumerations by VAL_ name, "NotAvailable", and for J1939-71
// parameters "Error" and "reserved(raw n)"; DM1/DM2 with their lamps and DTCs. The native
// messages on Proprietary B are decoded only from the gateway address (they carry no maker
// header); 61184 frames to the gateway are GatewayCommand, from it GatewayCommandAck.
// Multi-frame messages (a DM1 with two or more DTCs) arrive as TP.CM BAM + TP.DT frames: they are
// reassembled from consecutive lines (per source, in order, no timeouts) and the last packet's
// line carries the decoded message; connection-mode transfers (RTS/CTS) are named, not
// reassembled. Stateful (the reassembly), so one object per input stream.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "can/candump_format.hpp"
#include "can/j1939/j1939_id.hpp"
#include "can/j1939/tp_bam_assembler.hpp"

namespace cgw::can {

struct J1939DecodeOptions {
  std::uint8_t gateway_address = j1939::kDefaultGatewayAddress;
};

class J1939FrameText {
 public:
  explicit J1939FrameText(J1939DecodeOptions opt) : opt_(opt) {}

  // One output line: the frame in candump -L syntax ("(ts) iface ID#DATA"), two spaces, the text.
  std::string describe_record(const CandumpRecord& r);

 private:
  std::string describe_frame(const can_frame& f, bool fd);
  std::string describe_payload(const j1939::J1939Id& id, std::span<const std::uint8_t> payload);
  std::string describe_transport(const j1939::J1939Id& id, std::span<const std::uint8_t> payload);

  J1939DecodeOptions opt_;
  j1939::BamAssembler bam_;
};

}  // namespace cgw::can
