// BAM reassembly of multi-packet broadcasts (a DM1 with two DTCs) from raw TP.CM/TP.DT payloads.
#include "can/j1939/tp_bam_assembler.hpp"

#include <array>
#include <vector>

#include <gtest/gtest.h>

#include "can/j1939/j1939_id.hpp"

namespace {

using namespace cgw::can::j1939;
using Kind = BamAssembler::Step::Kind;
using Bytes = std::array<std::uint8_t, 8>;

// BAM: 10 bytes of PGN 65226 (0x00FECA) in 2 packets.
constexpr Bytes kBam{0x20, 0x0A, 0x00, 0x02, 0xFF, 0xCA, 0xFE, 0x00};
constexpr Bytes kDt1{0x01, 0x11, 0xFF, 0xF6, 0x0C, 0x02, 0x05, 0x00};
constexpr Bytes kDt2{0x02, 0xE0, 0xEC, 0x01, 0xFF, 0xFF, 0xFF, 0xFF};

TEST(J1939TpBam, ParsesConnectionManagement) {
  const auto cm = parse_tp_cm(kBam);
  ASSERT_TRUE(cm);
  EXPECT_EQ(cm->control, kTpControlBam);
  EXPECT_EQ(cm->size, 10);
  EXPECT_EQ(cm->packets, 2);
  EXPECT_EQ(cm->pgn, kPgnDm1);
  EXPECT_FALSE(parse_tp_cm(std::span<const std::uint8_t>(kBam.data(), 7)));
}

TEST(J1939TpBam, ReassemblesInOrder) {
  BamAssembler a;
  const auto s = a.on_connection_management(0x80, kBam);
  EXPECT_EQ(s.kind, Kind::started);
  EXPECT_EQ(s.pgn, kPgnDm1);
  const auto p1 = a.on_data_transfer(0x80, kDt1);
  EXPECT_EQ(p1.kind, Kind::packet);
  EXPECT_EQ(p1.sequence, 1);
  const auto p2 = a.on_data_transfer(0x80, kDt2);
  ASSERT_EQ(p2.kind, Kind::completed);
  EXPECT_EQ(p2.pgn, kPgnDm1);
  EXPECT_EQ(
      std::vector<std::uint8_t>(p2.payload.begin(), p2.payload.end()),
      (std::vector<std::uint8_t>{0x11, 0xFF, 0xF6, 0x0C, 0x02, 0x05, 0x00, 0xE0, 0xEC, 0x01}));
  // Done: another packet has no message to go to.
  EXPECT_EQ(a.on_data_transfer(0x80, kDt2).kind, Kind::ignored);
}

TEST(J1939TpBam, KeepsSourcesApart) {
  BamAssembler a;
  a.on_connection_management(0x80, kBam);
  a.on_connection_management(0x81, kBam);
  EXPECT_EQ(a.on_data_transfer(0x81, kDt1).kind, Kind::packet);
  EXPECT_EQ(a.on_data_transfer(0x80, kDt1).kind, Kind::packet);
  EXPECT_EQ(a.on_data_transfer(0x80, kDt2).kind, Kind::completed);
  EXPECT_EQ(a.on_data_transfer(0x81, kDt2).kind, Kind::completed);
  EXPECT_EQ(a.on_data_transfer(0x82, kDt1).kind, Kind::ignored);
}

TEST(J1939TpBam, OutOfOrderDropsAndANewBamReplaces) {
  BamAssembler a;
  a.on_connection_management(0x80, kBam);
  const auto skipped = a.on_data_transfer(0x80, kDt2);
  EXPECT_EQ(skipped.kind, Kind::ignored);
  EXPECT_NE(skipped.note.find("out of order"), std::string_view::npos);
  EXPECT_EQ(a.on_data_transfer(0x80, kDt1).kind, Kind::ignored);  // dropped

  a.on_connection_management(0x80, kBam);
  a.on_data_transfer(0x80, kDt1);
  const auto again = a.on_connection_management(0x80, kBam);
  EXPECT_EQ(again.kind, Kind::started);
  EXPECT_FALSE(again.note.empty());
  EXPECT_EQ(a.on_data_transfer(0x80, kDt1).kind, Kind::packet);
  EXPECT_EQ(a.on_data_transfer(0x80, kDt2).kind, Kind::completed);
}

TEST(J1939TpBam, RefusesWhatIsNotABam) {
  BamAssembler a;
  const Bytes rts{0x10, 0x0A, 0x00, 0x02, 0xFF, 0xCA, 0xFE, 0x00};
  EXPECT_EQ(a.on_connection_management(0x80, rts).kind, Kind::ignored);
  const Bytes wrong_count{0x20, 0x0A, 0x00, 0x03, 0xFF, 0xCA, 0xFE, 0x00};
  EXPECT_EQ(a.on_connection_management(0x80, wrong_count).kind, Kind::ignored);
  const Bytes too_small{0x20, 0x08, 0x00, 0x02, 0xFF, 0xCA, 0xFE, 0x00};
  EXPECT_EQ(a.on_connection_management(0x80, too_small).kind, Kind::ignored);
  EXPECT_EQ(a.on_data_transfer(0x80, kDt1).kind, Kind::ignored);
}

}  // namespace
