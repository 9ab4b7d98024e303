// Human-readable text of frames under the NMEA 2000 profile, as compass-decode --profile
// nmea2000 prints them:
//   "VesselHeading pgn=127250 src=35 dst=255 prio=2  SID=0  Heading=3.1410 rad  ...
//   Reference=Magnetic"
// Signals of the NMEA 2000 catalog (can/nmea2000/n2k_catalog.hpp) with the decimals of their
// resolution and their unit (rad, rad/s, s, d; deg, %, uT for the proprietary PGNs), lookups by
// name, "NotAvailable" and "Error" for those raw values. Fast packets (126996 Product
// Information, 126464 PGN List) are reassembled from consecutive lines (per source and PGN, by
// the log's timestamps): each frame's line says which frame it is, the last one carries the
// decoded packet. Stateful (the reassembly), so one object per input stream.
#pragma once

#include <cstdint>
#include <string>

#include "can/candump_format.hpp"
#include "can/nmea2000/fast_packet_assembler.hpp"
#include "can/nmea2000/n2k_catalog.hpp"

namespace cgw::can {

struct N2kDecodeOptions {
  std::uint16_t manufacturer_code = n2k::kDefaultManufacturerCode;
  std::uint8_t gateway_address = n2k::kDefaultGatewayAddress;  // 61184 to it = command, else ack
};

class N2kFrameText {
 public:
  explicit N2kFrameText(N2kDecodeOptions opt) : opt_(opt) {}

  // One output line: the frame in candump -L syntax ("(ts) iface ID#DATA"), two spaces, the text.
  std::string describe_record(const CandumpRecord& r);

 private:
  std::string describe_frame(const can_frame& f, bool fd,
                             n2k::FastPacketAssembler::Clock::time_point t);
  std::string describe_fast_packet(const n2k::N2kId& id, const can_frame& f,
                                   n2k::FastPacketAssembler::Clock::time_point t);
  n2k::FastPacketAssembler::Clock::time_point time_of(const CandumpRecord& r);

  N2kDecodeOptions opt_;
  n2k::FastPacketAssembler assembler_;
  n2k::FastPacketAssembler::Clock::time_point last_{};  // for lines without a timestamp
};

}  // namespace cgw::can
