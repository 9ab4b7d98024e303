// Identifiers: base + slot * stride + node, standard by default and extended as an option; with
// extended IDs the command pair is addressed J1939 Proprietary A (from any sender, ack back to it).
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

TEST(IdScheme, TheNewMessagesTakeSlotsEightAndNine) {
  EXPECT_EQ(can_id(MessageKind::gateway_counters, default_scheme(false, 0)), 0x580u);
  EXPECT_EQ(can_id(MessageKind::gateway_drops, default_scheme(false, 15)), 0x59Fu);
  EXPECT_EQ(can_id(MessageKind::gateway_counters, default_scheme(true, 0x23)),
            0x18FF4823u | CAN_EFF_FLAG);  // Proprietary B 0xFF48 from 0x23
  EXPECT_EQ(can_id(MessageKind::gateway_drops, default_scheme(true, 0x23)),
            0x18FF4923u | CAN_EFF_FLAG);
}

// Issue 11, item 11: with 29-bit IDs GatewayCommand carried the gateway's own address as its
// source (0x18FF43nn), so a J1939 tool, which sends from its own address, could not command it.
TEST(IdScheme, TwentyNineBitCommandSourceIsTheSender) {
  const IdScheme s = default_scheme(true, 0x23);
  const canid_t from_f9 = command_id(s, 0xF9);
  EXPECT_EQ(from_f9, 0x18EF23F9u | CAN_EFF_FLAG);
  EXPECT_EQ((from_f9 >> 26) & 7u, 6u);            // the base's priority
  EXPECT_EQ((from_f9 >> 8) & 0x3FF00u, 0xEF00u);  // PGN 61184, Proprietary A (PDU1)
  EXPECT_EQ((from_f9 >> 8) & 0xFFu, 0x23u);       // destination = our node
  EXPECT_EQ(from_f9 & 0xFFu, 0xF9u);              // source = the tool
  EXPECT_EQ(ack_id(s, 0xF9), 0x18EFF923u | CAN_EFF_FLAG);
  EXPECT_EQ(ack_id(s, 0x22), 0x18EF2223u | CAN_EFF_FLAG);
  EXPECT_EQ(can_id(MessageKind::gateway_command, s), command_id(s, kDefaultToolAddress));

  for (const std::uint8_t sender :
       {std::uint8_t{0xF9}, std::uint8_t{0x22}, std::uint8_t{0}, std::uint8_t{253}}) {
    const auto c = identify(command_id(s, sender), s);
    ASSERT_TRUE(c) << int{sender};
    EXPECT_EQ(c->kind, MessageKind::gateway_command);
    EXPECT_EQ(c->node_id, 0x23);
    EXPECT_EQ(c->peer, sender);
    const auto a = identify(ack_id(s, sender), s);
    ASSERT_TRUE(a) << int{sender};
    EXPECT_EQ(a->kind, MessageKind::gateway_command_ack);
    EXPECT_EQ(a->node_id, 0x23);
    EXPECT_EQ(a->peer, sender);
  }
  // Any priority: a J1939 tool chooses its own.
  const auto prio3 = identify(0x0CEF23F9u | CAN_EFF_FLAG, s);
  ASSERT_TRUE(prio3);
  EXPECT_EQ(prio3->kind, MessageKind::gateway_command);
  // The priority comes from the base.
  EXPECT_EQ(command_id(IdScheme{0x1CFF0000, 5, true}, 0x80), 0x1CEF0580u | CAN_EFF_FLAG);
  // Not ours: to another node, from the null or the global address, on another data page; the
  // old Proprietary B slots of the pair are nothing any more.
  EXPECT_FALSE(identify(0x18EF24F9u | CAN_EFF_FLAG, s));
  EXPECT_FALSE(identify(0x18EF23FEu | CAN_EFF_FLAG, s));
  EXPECT_FALSE(identify(0x18EF23FFu | CAN_EFF_FLAG, s));
  EXPECT_FALSE(identify(0x19EF23F9u | CAN_EFF_FLAG, s));
  EXPECT_FALSE(identify(0x18FF4323u | CAN_EFF_FLAG, s));
  EXPECT_FALSE(identify(0x18FF4423u | CAN_EFF_FLAG, s));
  // 11-bit IDs carry no address.
  const IdScheme st = default_scheme(false, 4);
  EXPECT_EQ(command_id(st, 0xF9), 0x534u);
  EXPECT_EQ(ack_id(st, 0x22), 0x544u);
  EXPECT_FALSE(identify(0x534, st)->peer);
}

TEST(IdScheme, IdentifyInvertsCanIdForEveryMessageAndNode) {
  for (const bool extended : {false, true}) {
    for (const unsigned node : {0u, 1u, 15u}) {
      const IdScheme s = default_scheme(extended, static_cast<std::uint8_t>(node));
      for (std::size_t k = 0; k < kMessageKindCount; ++k) {
        const auto kind = static_cast<MessageKind>(k);
        // The broadcast messages of any node; the 29-bit pair relative to the node it names.
        const auto id = identify(can_id(kind, s), default_scheme(extended, 0));
        const auto own = identify(can_id(kind, s), s);
        ASSERT_TRUE(own) << k;
        EXPECT_EQ(own->kind, kind);
        EXPECT_EQ(own->node_id, node);
        const bool pair =
            kind == MessageKind::gateway_command || kind == MessageKind::gateway_command_ack;
        if (extended && pair) {
          EXPECT_EQ(own->peer, kDefaultToolAddress);
          continue;
        }
        ASSERT_TRUE(id) << k;
        EXPECT_EQ(id->kind, kind);
        EXPECT_EQ(id->node_id, node);
        EXPECT_FALSE(id->peer);
      }
    }
  }
}

TEST(IdScheme, IdentifyRejectsForeignFrames) {
  const IdScheme s = default_scheme(false);
  EXPECT_FALSE(identify(0x4FF, s));
  EXPECT_FALSE(identify(0x5B0, s));  // slot 11 is reserved
  EXPECT_FALSE(identify(0x600, s));  // outside the 16-slot block
  EXPECT_FALSE(identify(0x500 | CAN_EFF_FLAG, s));
  EXPECT_FALSE(identify(0x500 | CAN_RTR_FLAG, s));
  EXPECT_FALSE(identify(0x500 | CAN_ERR_FLAG, s));
  const IdScheme e = default_scheme(true);
  EXPECT_FALSE(identify(0x18FF4000u, e));                 // same bits, but a standard frame
  EXPECT_FALSE(identify(0x18FF40FEu | CAN_EFF_FLAG, e));  // node 254 is J1939's null address
  EXPECT_FALSE(identify(0x18FF4B00u | CAN_EFF_FLAG, e));  // slot 11 is reserved
  EXPECT_FALSE(identify(0x18FF5000u | CAN_EFF_FLAG, e));  // outside the block
}

TEST(IdScheme, ValidationNamesTheProblem) {
  EXPECT_FALSE(validate(default_scheme(false, 15)));
  EXPECT_FALSE(validate(default_scheme(true, 253)));
  EXPECT_FALSE(validate(IdScheme{0x700, 0, false}));
  EXPECT_FALSE(validate(IdScheme{0x18FF0000, 0, true}));
  const auto node = validate(IdScheme{0x500, 16, false});
  ASSERT_TRUE(node);
  EXPECT_NE(node->find("node id 16"), std::string::npos) << *node;
  // A base covers 16 slots: 0x580 (8 slots, the old alignment) no longer fits.
  const auto align = validate(IdScheme{0x580, 0, false});
  ASSERT_TRUE(align);
  EXPECT_NE(align->find("multiple of 0x100"), std::string::npos) << *align;
  const auto ext_align = validate(IdScheme{0x18FF4800, 0, true});
  ASSERT_TRUE(ext_align);
  EXPECT_NE(ext_align->find("multiple of 0x1000"), std::string::npos) << *ext_align;
  EXPECT_TRUE(validate(IdScheme{0x780, 0, false}));
  EXPECT_TRUE(validate(IdScheme{0x800, 0, false}));
  EXPECT_TRUE(validate(IdScheme{0x20000000, 0, true}));
  EXPECT_TRUE(validate(IdScheme{0x18FF4000, 254, true}));
  // The command pair's PGN cannot also hold the broadcast messages.
  const auto on_pair = validate(IdScheme{0x18EF0000, 0, true});
  ASSERT_TRUE(on_pair);
  EXPECT_NE(on_pair->find("0xEF00"), std::string::npos) << *on_pair;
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

// 29-bit: our node as destination of PGN 0xEF00, from any source, at any priority.
TEST(IdScheme, TwentyNineBitReceiveFilterTakesCommandsFromAnySource) {
  const IdScheme s = default_scheme(true, 0x23);
  const auto filters = gateway_receive_filters(s);
  ASSERT_EQ(filters.size(), 1u);
  const auto passes = [&](canid_t id) {
    return (id & filters[0].can_mask) == (filters[0].can_id & filters[0].can_mask);
  };
  for (const std::uint8_t sender : {std::uint8_t{0xF9}, std::uint8_t{0x22}, std::uint8_t{0x23}}) {
    EXPECT_TRUE(passes(command_id(s, sender))) << int{sender};
  }
  EXPECT_TRUE(passes(0x0CEF2380u | CAN_EFF_FLAG));                 // priority 3
  EXPECT_TRUE(passes(0x18EF23F9u | CAN_EFF_FLAG | CAN_RTR_FLAG));  // answered with Malformed
  EXPECT_FALSE(passes(0x18EF24F9u | CAN_EFF_FLAG));                // to another node
  EXPECT_FALSE(passes(ack_id(s, 0xF9)));                           // an ack, not a command
  EXPECT_FALSE(passes(0x19EF23F9u | CAN_EFF_FLAG));                // data page 1
  EXPECT_FALSE(passes(0x18FF4323u | CAN_EFF_FLAG));                // the old Proprietary B slot
  EXPECT_FALSE(passes(0x18EF23F9u & CAN_SFF_MASK));                // a standard frame
}

}  // namespace
