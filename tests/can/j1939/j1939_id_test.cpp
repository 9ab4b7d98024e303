// J1939 identifiers: priority, PGN, source and destination in and out of the 29-bit CAN ID.
#include "can/j1939/j1939_id.hpp"

#include <array>

#include <gtest/gtest.h>

namespace {

using namespace cgw::can::j1939;

TEST(J1939Id, BroadcastPgnCarriesItsGroupExtension) {
  const J1939Id vds{.priority = 6, .pgn = kPgnVehicleDirectionSpeed, .source = 0x80};
  EXPECT_EQ(to_can_id(vds), 0x18FEE880u | CAN_EFF_FLAG);
  const J1939Id ssi{.priority = 3, .pgn = kPgnSlopeSensorInformation, .source = 0x80};
  EXPECT_EQ(to_can_id(ssi), 0x0CF01380u | CAN_EFF_FLAG);
  // A destination means nothing on PDU2: it is not encoded.
  const J1939Id addressed_pdu2{.priority = 6, .pgn = 0xFF40, .source = 0x80, .destination = 0x12};
  EXPECT_EQ(to_can_id(addressed_pdu2), 0x18FF4080u | CAN_EFF_FLAG);
}

TEST(J1939Id, AddressedPgnCarriesTheDestination) {
  const J1939Id command{
      .priority = 6, .pgn = kPgnProprietaryA, .source = 0xF9, .destination = 0x80};
  EXPECT_EQ(to_can_id(command), 0x18EF80F9u | CAN_EFF_FLAG);
  const auto back = parse_can_id(to_can_id(command));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, command);
  // The low byte of a PDU1 PGN is not part of it.
  const J1939Id sloppy{.priority = 6, .pgn = 0xEF55, .source = 0xF9, .destination = 0x80};
  EXPECT_EQ(to_can_id(sloppy), to_can_id(command));
}

TEST(J1939Id, ParseRoundTripsEveryKindOfPgn) {
  for (const std::uint32_t pgn :
       {0xEF00u, 0xFEE8u, 0xF013u, 0xFECAu, 0xFF47u, 0x1EF00u, 0x1FF10u}) {
    for (const std::uint8_t prio : {std::uint8_t{0}, std::uint8_t{3}, std::uint8_t{7}}) {
      const J1939Id id{.priority = prio,
                       .pgn = pgn,
                       .source = 0x42,
                       .destination = is_pdu1_pgn(pgn) ? std::uint8_t{0x17} : kGlobalAddress};
      const auto back = parse_can_id(to_can_id(id));
      ASSERT_TRUE(back) << pgn;
      EXPECT_EQ(*back, id) << pgn;
    }
  }
}

TEST(J1939Id, RefusesStandardRemoteAndErrorFrames) {
  EXPECT_FALSE(parse_can_id(0x500));
  EXPECT_FALSE(parse_can_id(0x18FEE880u | CAN_EFF_FLAG | CAN_RTR_FLAG));
  EXPECT_FALSE(parse_can_id(CAN_ERR_FLAG | 0x40u));
}

TEST(J1939Id, MakeFrameCopiesAtMostEightBytes) {
  const std::array<std::uint8_t, 10> bytes{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const can_frame f = make_frame({.pgn = kPgnDm1, .source = 0x80}, bytes);
  EXPECT_EQ(f.can_id, 0x18FECA80u | CAN_EFF_FLAG);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[7], 8);
  const can_frame g = make_frame({.pgn = kPgnRequest, .source = 0xF9, .destination = 0x80},
                                 std::span<const std::uint8_t>(bytes.data(), 3));
  EXPECT_EQ(g.can_id, 0x18EA80F9u | CAN_EFF_FLAG);
  EXPECT_EQ(g.len, 3);
}

}  // namespace
