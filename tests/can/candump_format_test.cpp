// Parsing candump output. The lines are verbatim can-utils output (candump of Debian 12's
// can-utils 2023.03, captured on vcan0 under tools/vcan-run with the flags named in each case).
#include "can/candump_format.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

using namespace cgw::can;

struct Case {
  const char* flags;
  const char* line;
  const char* timestamp;
  const char* interface;
  canid_t id;
  std::vector<std::uint8_t> data;
  std::uint8_t len;
  bool fd = false;
  char direction = 0;
};

const std::vector<Case> kCases = {
    {"-L",
     "(1797187151.727900) vcan0 123#DEADBEEF",
     "1797187151.727900",
     "vcan0",
     0x123,
     {0xDE, 0xAD, 0xBE, 0xEF},
     4},
    {"-L",
     "(1797187151.881650) vcan0 18FF4023#0102030405060708",
     "1797187151.881650",
     "vcan0",
     0x18FF4023 | CAN_EFF_FLAG,
     {1, 2, 3, 4, 5, 6, 7, 8},
     8},
    {"-L",
     "(1797187152.059764) vcan0 456#R",
     "1797187152.059764",
     "vcan0",
     0x456 | CAN_RTR_FLAG,
     {},
     0},
    {"-L",
     "(1797187152.157672) vcan0 456#R3",
     "1797187152.157672",
     "vcan0",
     0x456 | CAN_RTR_FLAG,
     {},
     3},
    {"-L", "(1797187152.236345) vcan0 001#", "1797187152.236345", "vcan0", 0x001, {}, 0},
    {"-L (two interfaces)",
     "(1797187152.524378)  can0 500#00FF",
     "1797187152.524378",
     "can0",
     0x500,
     {0x00, 0xFF},
     2},
    {"-L",
     "(1797187152.360931) vcan0 20000044#0004000000000000",
     "1797187152.360931",
     "vcan0",
     CAN_ERR_FLAG | 0x44,
     {0, 4, 0, 0, 0, 0, 0, 0},
     8},
    {"-L -x",
     "(1797187151.727900) vcan0 123#DEADBEEF T",
     "1797187151.727900",
     "vcan0",
     0x123,
     {0xDE, 0xAD, 0xBE, 0xEF},
     4,
     false,
     'T'},
    {"-L",
     "(1797187152.965991) vcan0 123##5112233",
     "1797187152.965991",
     "vcan0",
     0x123,
     {0x11, 0x22, 0x33},
     3,
     true},
    {"cansend syntax",
     "(0.000001) slcan0 7FF#00.11.22",
     "0.000001",
     "slcan0",
     0x7FF,
     {0x00, 0x11, 0x22},
     3},
    {"", "  vcan0  123   [4]  DE AD BE EF", "", "vcan0", 0x123, {0xDE, 0xAD, 0xBE, 0xEF}, 4},
    {"",
     "  vcan0  18FF4023   [8]  01 02 03 04 05 06 07 08",
     "",
     "vcan0",
     0x18FF4023 | CAN_EFF_FLAG,
     {1, 2, 3, 4, 5, 6, 7, 8},
     8},
    {"", "  vcan0       456   [3]  remote request", "", "vcan0", 0x456 | CAN_RTR_FLAG, {}, 3},
    {"", "  vcan0       001   [0] ", "", "vcan0", 0x001, {}, 0},
    {"", "  vcan0       123  [03]  11 22 33", "", "vcan0", 0x123, {0x11, 0x22, 0x33}, 3, true},
    {"-t a",
     " (1797187151.727900)  vcan0  123   [4]  DE AD BE EF",
     "1797187151.727900",
     "vcan0",
     0x123,
     {0xDE, 0xAD, 0xBE, 0xEF},
     4},
    {"-t A",
     " (2026-12-13 18:39:11.727900)  vcan0  123   [4]  DE AD BE EF",
     "2026-12-13 18:39:11.727900",
     "vcan0",
     0x123,
     {0xDE, 0xAD, 0xBE, 0xEF},
     4},
    {"-a -x",
     "  vcan0  TX - -  18FF4023   [8]  01 02 03 04 05 06 07 08   '........'",
     "",
     "vcan0",
     0x18FF4023 | CAN_EFF_FLAG,
     {1, 2, 3, 4, 5, 6, 7, 8},
     8,
     false,
     'T'},
    {"-a -x",
     "  vcan0  TX B -       123  [03]  11 22 33                  '.\"3'",
     "",
     "vcan0",
     0x123,
     {0x11, 0x22, 0x33},
     3,
     true,
     'T'},
    {"-e -t d",
     " (000.056149)  vcan0  20000044   [8]  00 04 00 00 00 00 00 00   ERRORFRAME",
     "000.056149",
     "vcan0",
     CAN_ERR_FLAG | 0x44,
     {0, 4, 0, 0, 0, 0, 0, 0},
     8},
};

TEST(CandumpFormat, ParsesRealCandumpOutput) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.flags) + ": " + c.line);
    const CandumpParse p = parse_candump_line(c.line);
    ASSERT_EQ(p.kind, CandumpLineKind::frame);
    EXPECT_EQ(p.record.timestamp, c.timestamp);
    EXPECT_EQ(p.record.interface, c.interface);
    EXPECT_EQ(p.record.frame.can_id, c.id);
    EXPECT_EQ(p.record.frame.len, c.len);
    EXPECT_EQ(p.record.fd, c.fd);
    EXPECT_EQ(p.record.direction, c.direction);
    ASSERT_LE(c.data.size(), 8u);
    const std::vector<std::uint8_t> got(p.record.frame.data, p.record.frame.data + c.data.size());
    EXPECT_EQ(got, c.data);
  }
}

TEST(CandumpFormat, BlankCommentAndGarbageLines) {
  EXPECT_EQ(parse_candump_line("").kind, CandumpLineKind::blank);
  EXPECT_EQ(parse_candump_line("   ").kind, CandumpLineKind::blank);
  EXPECT_EQ(parse_candump_line("# a comment").kind, CandumpLineKind::blank);
  for (const char* bad :
       {"\tbus-off", "\tcontroller-problem{rx-error-warning}", "hello world", "(123.4 vcan0 123#00",
        "(1.0) vcan0 12#00", "(1.0) vcan0 800#00", "(1.0) vcan0 123#0", "(1.0) vcan0 123#GG",
        "(1.0) vcan0 123#001122334455667788", "(1.0) vcan0 123#00 X", "  vcan0  123   [9]  00",
        "  vcan0  123   [2]  00", "  vcan0  123   4  00", "(1.0) vcan0 40000000#00"}) {
    EXPECT_EQ(parse_candump_line(bad).kind, CandumpLineKind::unparsable) << bad;
  }
}

TEST(CandumpFormat, LogFrameFormatRoundTrips) {
  for (const char* text : {"123#DEADBEEF", "18FF4023#0102030405060708", "456#R", "456#R3", "001#",
                           "20000044#0004000000000000", "7FF#FF"}) {
    const CandumpParse p = parse_candump_line(std::string("(1.000000) can0 ") + text);
    ASSERT_EQ(p.kind, CandumpLineKind::frame) << text;
    EXPECT_EQ(format_log_frame(p.record.frame), text);
  }
}

}  // namespace
