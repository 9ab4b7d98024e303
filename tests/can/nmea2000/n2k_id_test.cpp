// NMEA 2000 identifiers: the research doc's table (§1.1), PDU1 destinations, PDU2 group
// extensions, and what is not an NMEA 2000 identifier.
#include "can/nmea2000/n2k_id.hpp"

#include <gtest/gtest.h>

namespace {

using namespace cgw::can::n2k;

struct Row {
  std::uint32_t pgn;
  std::uint8_t priority;
  std::uint8_t destination;
  canid_t id;  // without CAN_EFF_FLAG
};

// docs research §1.1, source address 0x23.
constexpr Row kTable[] = {
    {127250, 2, 0xFF, 0x09F11223},  // Vessel Heading
    {127251, 2, 0xFF, 0x09F11323},  // Rate of Turn
    {127257, 3, 0xFF, 0x0DF11923},  // Attitude
    {60928, 6, 0xFF, 0x18EEFF23},   // Address Claim to global
    {59904, 6, 0xFF, 0x18EAFF23},   // ISO Request to global
};

TEST(N2kId, ResearchTableEncodesAndParses) {
  for (const Row& r : kTable) {
    const N2kId id{
        .priority = r.priority, .pgn = r.pgn, .source = 0x23, .destination = r.destination};
    EXPECT_EQ(to_can_id(id), r.id | CAN_EFF_FLAG) << r.pgn;
    const auto back = parse_can_id(r.id | CAN_EFF_FLAG);
    ASSERT_TRUE(back) << r.pgn;
    EXPECT_EQ(*back, id) << r.pgn;
  }
}

TEST(N2kId, Pdu1CarriesTheDestinationInPs) {
  // Proprietary addressed 61184 from the tool 0xF9 to the gateway 0x23 (research §3 example).
  const N2kId cmd{.priority = 6, .pgn = 61184, .source = 0xF9, .destination = 0x23};
  EXPECT_EQ(to_can_id(cmd), 0x18EF23F9u | CAN_EFF_FLAG);
  const auto back = parse_can_id(0x18EF23F9u | CAN_EFF_FLAG);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pgn, 61184u);
  EXPECT_EQ(back->destination, 0x23);
  EXPECT_EQ(back->source, 0xF9);
  // A PDU1 PGN's low byte is not part of it: 59904 + 5 still encodes as 59904.
  EXPECT_EQ(to_can_id({.priority = 6, .pgn = 59904 + 5, .source = 1, .destination = 2}),
            to_can_id({.priority = 6, .pgn = 59904, .source = 1, .destination = 2}));
  EXPECT_TRUE(is_pdu1(59392));
  EXPECT_TRUE(is_pdu1(126208));
  EXPECT_TRUE(is_pdu1(126464));
  EXPECT_FALSE(is_pdu1(126996));
  EXPECT_FALSE(is_pdu1(65285));
}

TEST(N2kId, Pdu2IsAlwaysGlobal) {
  // The destination of a PDU2 PGN cannot be carried: it is ignored and parses as global.
  const N2kId status{.priority = 6, .pgn = 65285, .source = 0x23, .destination = 0x10};
  EXPECT_EQ(to_can_id(status), 0x18FF0523u | CAN_EFF_FLAG);
  const auto back = parse_can_id(to_can_id(status));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pgn, 65285u);
  EXPECT_EQ(back->destination, kGlobalAddress);
  // Data page 1: 126996 Product Information = 0x1F014.
  EXPECT_EQ(to_can_id({.priority = 6, .pgn = 126996, .source = 0x23}), 0x19F01423u | CAN_EFF_FLAG);
}

TEST(N2kId, PriorityAndSourceRoundTrip) {
  for (std::uint8_t prio = 0; prio < 8; ++prio) {
    for (const int s : {0, 1, 0x23, 0xFD, 0xFE, 0xFF}) {
      const auto src = static_cast<std::uint8_t>(s);
      const N2kId id{.priority = prio, .pgn = 127250, .source = src};
      EXPECT_EQ(parse_can_id(to_can_id(id)), id);
    }
  }
  // Out-of-range fields are masked to their width.
  EXPECT_EQ(to_can_id({.priority = 9, .pgn = 127250, .source = 0x23}),
            to_can_id({.priority = 1, .pgn = 127250, .source = 0x23}));
}

TEST(N2kId, StandardRemoteAndErrorFramesAreNotNmea2000) {
  EXPECT_FALSE(parse_can_id(0x500));
  EXPECT_FALSE(parse_can_id(0x09F11223u | CAN_EFF_FLAG | CAN_RTR_FLAG));
  EXPECT_FALSE(parse_can_id(0x20000040u | CAN_ERR_FLAG));
  EXPECT_FALSE(parse_can_id(0x09F11223u));  // no EFF flag: an 11-bit ID with junk bits
}

TEST(N2kId, ProprietaryRanges) {
  EXPECT_TRUE(is_proprietary_single_frame(61184));
  EXPECT_TRUE(is_proprietary_single_frame(65280));
  EXPECT_TRUE(is_proprietary_single_frame(65535));
  EXPECT_FALSE(is_proprietary_single_frame(65279));
  EXPECT_FALSE(is_proprietary_single_frame(126720));
}

}  // namespace
