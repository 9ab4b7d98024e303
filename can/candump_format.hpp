// The text formats of can-utils' candump (lib.c), as the decoder tool reads them:
//   log (-L):   "(1700000000.123456) vcan0 123#DEADBEEF" [" R"|" T" with -x]; "123#R", "123#R3"
//               remote; "123##1..." CAN FD; "20000040#..." error frames (8 digits, bit 29 set)
//   default:    "  vcan0  123   [4]  DE AD BE EF" with optional "(timestamp)" in front (-t
//   a/A/d/z),
//               optional "RX - -" columns (-x), "remote request", trailing ASCII (-a) or
//               "ERRORFRAME" (-e)
// Any interface name (can0, vcan0, slcan0, ...). Pure and noexcept; the record's views point into
// the parsed line.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <linux/can.h>

namespace cgw::can {

struct CandumpRecord {
  std::string_view timestamp;  // without the parentheses; empty when the line has none
  std::string_view interface;
  can_frame frame{};   // can_id carries CAN_EFF_FLAG / CAN_RTR_FLAG / CAN_ERR_FLAG as the kernel's
  bool fd = false;     // a CAN FD frame: recognised, not decoded (frame.len = its length)
  char direction = 0;  // 'R' or 'T' when candump -x printed it
};

enum class CandumpLineKind : std::uint8_t { frame, blank, unparsable };

struct CandumpParse {
  CandumpLineKind kind = CandumpLineKind::unparsable;
  CandumpRecord record;
};

CandumpParse parse_candump_line(std::string_view line) noexcept;

// "123#DEADBEEF", "18FF4023#01", "456#R", "20000040#..." (candump -L / cansend syntax).
std::string format_log_frame(const can_frame& f);

}  // namespace cgw::can
