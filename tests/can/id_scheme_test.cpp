// Identifiers: base + slot * stride + node, standard by default and extended as an option.
#include "can/id_scheme.hpp"

#include <gtest/gtest.h>

namespace {

using namespace cgw::can;

TEST(IdScheme, StandardLayout) {
  const IdScheme s = default_scheme(false, 5);
  EXPECT_EQ(can_id(MessageKind::compass_heading, s), 0x505u);
  EXPECT_EQ(can_id(MessageKind::gateway_command, s), 0x535u);
  EXPECT_EQ(can_id(MessageKind::gateway_health, s), 0x575u);
  EXPECT_EQ(can_id(MessageKind::compass_heading, s) & CAN_EFF_FLAG, 0u);
}

TEST(IdScheme, ExtendedLayoutIsJ1939ProprietaryB) {
  const IdScheme s = default_scheme(true, 0x23);
  const canid_t id = can_id(MessageKind::calibration_result, s);
  EXPECT_EQ(id, (0x18FF4623u | CAN_EFF_FLAG));
  EXPECT_EQ((id >> 26) & 7u, 6u);            // priority 6
  EXPECT_EQ((id >> 8) & 0x3FFFFu, 0xFF46u);  // PGN 65350 = 0xFF40 + slot 6
  EXPECT_EQ(id & 0xFFu, 0x23u);              // source address = node id
}

TEST(IdScheme, IdentifyInvertsCanIdForEveryMessageAndNode) {
  for (const bool extended : {false, true}) {
    for (const unsigned node : {0u, 1u, 15u}) {
      const IdScheme s = default_scheme(extended, static_cast<std::uint8_t>(node));
      for (std::size_t k = 0; k < kMessageKindCount; ++k) {
        const auto kind = static_cast<MessageKind>(k);
        const auto id = identify(can_id(kind, s), default_scheme(extended, 0));
        ASSERT_TRUE(id) << k;
        EXPECT_EQ(id->kind, kind);
        EXPECT_EQ(id->node_id, node);
      }
    }
  }
}

TEST(IdScheme, IdentifyRejectsForeignFrames) {
  const IdScheme s = default_scheme(false);
  EXPECT_FALSE(identify(0x4FF, s));
  EXPECT_FALSE(identify(0x580, s));
  EXPECT_FALSE(identify(0x500 | CAN_EFF_FLAG, s));
  EXPECT_FALSE(identify(0x500 | CAN_RTR_FLAG, s));
  EXPECT_FALSE(identify(0x500 | CAN_ERR_FLAG, s));
  const IdScheme e = default_scheme(true);
  EXPECT_FALSE(identify(0x18FF4000u, e));                 // same bits, but a standard frame
  EXPECT_FALSE(identify(0x18FF40FEu | CAN_EFF_FLAG, e));  // node 254 is J1939's null address
  EXPECT_FALSE(identify(0x18FF4800u | CAN_EFF_FLAG, e));  // slot 8 does not exist
}

TEST(IdScheme, ValidationNamesTheProblem) {
  EXPECT_FALSE(validate(default_scheme(false, 15)));
  EXPECT_FALSE(validate(default_scheme(true, 253)));
  EXPECT_FALSE(validate(IdScheme{0x780, 0, false}));
  const auto node = validate(IdScheme{0x500, 16, false});
  ASSERT_TRUE(node);
  EXPECT_NE(node->find("node id 16"), std::string::npos) << *node;
  const auto align = validate(IdScheme{0x510, 0, false});
  ASSERT_TRUE(align);
  EXPECT_NE(align->find("multiple of 0x80"), std::string::npos) << *align;
  EXPECT_TRUE(validate(IdScheme{0x800, 0, false}));
  EXPECT_TRUE(validate(IdScheme{0x20000000, 0, true}));
  EXPECT_TRUE(validate(IdScheme{0x18FF4000, 254, true}));
}

TEST(IdScheme, ReceiveFiltersMatchOnlyOurCommandsInOurFormat) {
  const IdScheme s = default_scheme(false, 4);
  const auto filters = gateway_receive_filters(s);
  ASSERT_EQ(filters.size(), 1u);
  const auto passes = [&](canid_t id) {
    return (id & filters[0].can_mask) == (filters[0].can_id & filters[0].can_mask);
  };
  EXPECT_TRUE(passes(0x534));
  EXPECT_TRUE(passes(0x534 | CAN_RTR_FLAG));  // answered with Malformed
  EXPECT_FALSE(passes(0x535));
  EXPECT_FALSE(passes(0x504));
  EXPECT_FALSE(passes(0x534 | CAN_EFF_FLAG));
}

}  // namespace
