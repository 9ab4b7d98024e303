// The rtnetlink link-report decoder: replies captured from the UML kernel (vcan0, and slcan as a
// real can-dev driver in error-passive and bus-off), hand-built messages for every controller
// state with error counters, other kinds, kernel errors, and truncated or inconsistent bytes
// (every prefix of the captures, and seeded random corruption: nothing may be read past the end,
// which the ASan tree checks).
#include "can/netlink_link_report.hpp"

#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>

#include "tests/can/netlink_golden_replies.hpp"

namespace {

using namespace cgw::can;
using cgw::can::test::kSlcanBusOff;
using cgw::can::test::kSlcanErrorPassive;
using cgw::can::test::kVcan0Up;

using Bytes = std::vector<std::uint8_t>;

// Builds netlink messages byte by byte, independently of the decoder's own structs.
class Builder {
 public:
  Builder& u8(std::uint8_t v) {
    b_.push_back(v);
    return *this;
  }
  Builder& u16(std::uint16_t v) {
    return u8(static_cast<std::uint8_t>(v & 0xff)).u8(static_cast<std::uint8_t>(v >> 8));
  }
  Builder& u32(std::uint32_t v) {
    return u16(static_cast<std::uint16_t>(v & 0xffff)).u16(static_cast<std::uint16_t>(v >> 16));
  }
  Builder& text(std::string_view s) {
    for (char c : s)
      u8(static_cast<std::uint8_t>(c));
    return u8(0);
  }
  Builder& pad() {
    while (b_.size() % 4 != 0)
      u8(0);
    return *this;
  }
  // A length-prefixed block (nlmsghdr: 32-bit length; nlattr: 16-bit length + 16-bit type).
  std::size_t begin_message(std::uint16_t type, std::uint32_t seq) {
    const std::size_t at = b_.size();
    u32(0).u16(type).u16(0).u32(seq).u32(0);
    return at;
  }
  void end_message(std::size_t at) {
    patch32(at, static_cast<std::uint32_t>(b_.size() - at));
    pad();
  }
  std::size_t begin_attr(std::uint16_t type) {
    const std::size_t at = b_.size();
    u16(0).u16(type);
    return at;
  }
  void end_attr(std::size_t at) {
    patch16(at, static_cast<std::uint16_t>(b_.size() - at));
    pad();
  }
  Builder& attr_u32(std::uint16_t type, std::uint32_t v) {
    const auto a = begin_attr(type);
    u32(v);
    end_attr(a);
    return *this;
  }
  Builder& ifinfo(int index, std::uint32_t flags) {
    return u8(AF_UNSPEC)
        .u8(0)
        .u16(280 /* ARPHRD_CAN */)
        .u32(static_cast<std::uint32_t>(index))
        .u32(flags)
        .u32(0);
  }
  const Bytes& bytes() const { return b_; }
  Bytes& bytes() { return b_; }

 private:
  void patch16(std::size_t at, std::uint16_t v) {
    b_[at] = static_cast<std::uint8_t>(v & 0xff);
    b_[at + 1] = static_cast<std::uint8_t>(v >> 8);
  }
  void patch32(std::size_t at, std::uint32_t v) {
    patch16(at, static_cast<std::uint16_t>(v & 0xffff));
    patch16(at + 2, static_cast<std::uint16_t>(v >> 16));
  }
  Bytes b_;
};

constexpr std::uint32_t kUp = IFF_UP | IFF_RUNNING | (1u << 16) /* IFF_LOWER_UP */;

// What newlink() puts in an RTM_NEWLINK, set fluently: CanLink().state(3).counters(128, 7).
struct CanLink {
  std::string_view kind_ = "can";
  std::optional<std::uint32_t> state_;
  std::optional<std::pair<std::uint16_t, std::uint16_t>> berr_;  // tx, rx
  bool with_data_ = true;
  std::uint32_t flags_ = kUp;
  std::uint16_t nested_ = 0;  // NLA_F_NESTED on the nested attributes, as newer kernels send

  CanLink& kind(std::string_view k) {
    kind_ = k;
    return *this;
  }
  CanLink& state(std::uint32_t s) {
    state_ = s;
    return *this;
  }
  CanLink& counters(std::uint16_t tx, std::uint16_t rx) {
    berr_ = {tx, rx};
    return *this;
  }
  CanLink& without_data() {
    with_data_ = false;
    return *this;
  }
  CanLink& flags(std::uint32_t f) {
    flags_ = f;
    return *this;
  }
  CanLink& nested() {
    nested_ = NLA_F_NESTED;
    return *this;
  }
};

Bytes newlink(const CanLink& l, std::uint32_t seq = 42) {
  Builder b;
  const auto m = b.begin_message(RTM_NEWLINK, seq);
  b.ifinfo(5, l.flags_);
  const auto name = b.begin_attr(IFLA_IFNAME);
  b.text("can7");
  b.end_attr(name);
  b.attr_u32(IFLA_MTU, 16);
  const auto info = b.begin_attr(IFLA_LINKINFO | l.nested_);
  const auto kind = b.begin_attr(IFLA_INFO_KIND);
  b.text(l.kind_);
  b.end_attr(kind);
  if (l.with_data_) {
    const auto data = b.begin_attr(IFLA_INFO_DATA | l.nested_);
    b.attr_u32(IFLA_CAN_CLOCK, 80000000);  // what a real driver puts before the state
    if (l.state_) b.attr_u32(IFLA_CAN_STATE, *l.state_);
    b.attr_u32(IFLA_CAN_RESTART_MS, 100);
    if (l.berr_) {
      const auto a = b.begin_attr(IFLA_CAN_BERR_COUNTER);
      b.u16(l.berr_->first).u16(l.berr_->second);
      b.end_attr(a);
    }
    b.end_attr(data);
  }
  b.end_attr(info);
  b.attr_u32(IFLA_GROUP, 0);
  b.end_message(m);
  return b.bytes();
}

LinkReply decode(const Bytes& b, std::uint32_t seq = 42) {
  return decode_link_reply(b, seq);
}

TEST(NetlinkLinkReport, Vcan0ReportsItsKindAndLinkButNoControllerState) {
  const LinkReply r = decode_link_reply(kVcan0Up, 7);
  ASSERT_EQ(r.kind, LinkReplyKind::report);
  EXPECT_EQ(r.report.index, 2);
  EXPECT_TRUE(r.report.up);
  EXPECT_TRUE(r.report.carrier);
  EXPECT_EQ(r.report.kind(), "vcan");
  EXPECT_EQ(r.report.can_state, std::nullopt);
  EXPECT_EQ(r.report.error_counters, std::nullopt);
}

TEST(NetlinkLinkReport, ARealCanDriverReportsItsControllerState) {
  const LinkReply r = decode_link_reply(kSlcanErrorPassive, 8);
  ASSERT_EQ(r.kind, LinkReplyKind::report);
  EXPECT_EQ(r.report.index, 3);
  EXPECT_EQ(r.report.kind(), "can");
  EXPECT_TRUE(r.report.up);
  EXPECT_TRUE(r.report.carrier);
  EXPECT_EQ(r.report.can_state, CanState::error_passive);
  EXPECT_EQ(r.report.error_counters, std::nullopt);  // slcan cannot read its counters
}

TEST(NetlinkLinkReport, BusOffDropsTheCarrierButNotTheLink) {
  const LinkReply r = decode_link_reply(kSlcanBusOff, 9);
  ASSERT_EQ(r.kind, LinkReplyKind::report);
  EXPECT_EQ(r.report.can_state, CanState::bus_off);
  EXPECT_TRUE(r.report.up);
  EXPECT_FALSE(r.report.carrier);
}

TEST(NetlinkLinkReport, EveryControllerStateWithErrorCounters) {
  const std::pair<std::uint32_t, CanState> states[] = {
      {CAN_STATE_ERROR_ACTIVE, CanState::error_active},
      {CAN_STATE_ERROR_WARNING, CanState::error_warning},
      {CAN_STATE_ERROR_PASSIVE, CanState::error_passive},
      {CAN_STATE_BUS_OFF, CanState::bus_off},
      {CAN_STATE_STOPPED, CanState::stopped},
      {CAN_STATE_SLEEPING, CanState::sleeping},
  };
  for (const auto& [wire, state] : states) {
    SCOPED_TRACE(can_state_name(state));
    const LinkReply r = decode(newlink(CanLink().state(wire).counters(128, 7)));
    ASSERT_EQ(r.kind, LinkReplyKind::report);
    EXPECT_EQ(r.report.index, 5);
    EXPECT_EQ(r.report.kind(), "can");
    EXPECT_EQ(r.report.can_state, state);
    EXPECT_EQ(r.report.error_counters, (ErrorCounters{128, 7}));
  }
  const LinkReply down = decode(newlink(CanLink().state(CAN_STATE_STOPPED).flags(0)));
  EXPECT_FALSE(down.report.up);
  EXPECT_FALSE(down.report.carrier);
}

TEST(NetlinkLinkReport, NestedFlagsOnAttributeTypesAreIgnored) {
  const LinkReply r = decode(newlink(CanLink().state(CAN_STATE_ERROR_WARNING).nested()));
  ASSERT_EQ(r.kind, LinkReplyKind::report);
  EXPECT_EQ(r.report.can_state, CanState::error_warning);
}

TEST(NetlinkLinkReport, AStateNumberFromANewerKernelIsLeftOutNotGuessed) {
  const LinkReply r = decode(newlink(CanLink().state(6)));
  ASSERT_EQ(r.kind, LinkReplyKind::report);
  EXPECT_EQ(r.report.can_state, std::nullopt);
}

TEST(NetlinkLinkReport, OnlyTheCanKindsDataIsReadAsCanAttributes) {
  // vcan and vxcan send no IFLA_INFO_DATA; a kind that does (here a made-up one, or "vlan") has
  // its own attribute numbers, where 4 is not IFLA_CAN_STATE.
  for (std::string_view kind : {"vcan", "vxcan", "vlan", "cannot"}) {
    SCOPED_TRACE(kind);
    const LinkReply r = decode(newlink(CanLink().kind(kind).state(CAN_STATE_BUS_OFF)));
    ASSERT_EQ(r.kind, LinkReplyKind::report);
    EXPECT_EQ(r.report.kind(), kind);
    EXPECT_EQ(r.report.can_state, std::nullopt);
  }
  const LinkReply no_data = decode(newlink(CanLink().kind("vxcan").without_data()));
  ASSERT_EQ(no_data.kind, LinkReplyKind::report);
  EXPECT_EQ(no_data.report.kind(), "vxcan");
  EXPECT_EQ(no_data.report.can_state, std::nullopt);
}

TEST(NetlinkLinkReport, ALongKindIsCut) {
  const LinkReply r = decode(newlink(CanLink().kind("averyveryverylongkind")));
  ASSERT_EQ(r.kind, LinkReplyKind::report);
  EXPECT_EQ(r.report.kind(), "averyveryverylo");
}

TEST(NetlinkLinkReport, RepliesToOtherRequestsAndAcksAreUnrelated) {
  EXPECT_EQ(decode(newlink(CanLink().state(0), 41)).kind, LinkReplyKind::unrelated);
  EXPECT_EQ(decode_link_reply(kVcan0Up, 8).kind, LinkReplyKind::unrelated);
  EXPECT_EQ(decode({}).kind, LinkReplyKind::unrelated);
  Builder ack;
  const auto m = ack.begin_message(NLMSG_ERROR, 42);
  ack.u32(0);  // error 0: an acknowledgement
  ack.end_message(m);
  EXPECT_EQ(decode(ack.bytes()).kind, LinkReplyKind::unrelated);
}

TEST(NetlinkLinkReport, AnEarlierReplyAheadOfOursIsSkipped) {
  Bytes both = newlink(CanLink().state(CAN_STATE_BUS_OFF), 41);
  const Bytes ours = newlink(CanLink().state(CAN_STATE_ERROR_ACTIVE), 42);
  both.insert(both.end(), ours.begin(), ours.end());
  const LinkReply r = decode(both);
  ASSERT_EQ(r.kind, LinkReplyKind::report);
  EXPECT_EQ(r.report.can_state, CanState::error_active);
}

TEST(NetlinkLinkReport, TheKernelsErrorIsReported) {
  Builder b;
  const auto m = b.begin_message(NLMSG_ERROR, 42);
  b.u32(static_cast<std::uint32_t>(-19));  // -ENODEV, then the request it refuses
  const auto inner = b.begin_message(RTM_GETLINK, 42);
  b.ifinfo(99, 0);
  b.end_message(inner);
  b.end_message(m);
  const LinkReply r = decode(b.bytes());
  EXPECT_EQ(r.kind, LinkReplyKind::error);
  EXPECT_EQ(r.error, 19);

  Builder positive;  // not an errno
  const auto p = positive.begin_message(NLMSG_ERROR, 42);
  positive.u32(5);
  positive.end_message(p);
  EXPECT_EQ(decode(positive.bytes()).kind, LinkReplyKind::malformed);
}

TEST(NetlinkLinkReport, EveryTruncationOfARealReplyIsMalformed) {
  for (const auto& [bytes, size, seq] :
       {std::tuple{kVcan0Up, sizeof kVcan0Up, 7u},
        std::tuple{kSlcanErrorPassive, sizeof kSlcanErrorPassive, 8u},
        std::tuple{kSlcanBusOff, sizeof kSlcanBusOff, 9u}}) {
    for (std::size_t n = 1; n < size; ++n) {
      const Bytes cut(bytes, bytes + n);  // its own allocation: ASan sees a read past the end
      ASSERT_EQ(decode_link_reply(cut, seq).kind, LinkReplyKind::malformed) << n;
    }
  }
}

TEST(NetlinkLinkReport, InconsistentLengthsAreMalformed) {
  const Bytes good = newlink(CanLink().state(CAN_STATE_ERROR_PASSIVE));
  ASSERT_EQ(decode(good).kind, LinkReplyKind::report);
  // Offsets in `good`: nlmsghdr 0..15, ifinfomsg 16..31, IFLA_IFNAME at 32 (len 9 -> 12 bytes),
  // IFLA_MTU at 44, IFLA_LINKINFO at 52, its IFLA_INFO_KIND at 56 ("can\0": 8 bytes), its
  // IFLA_INFO_DATA at 64, IFLA_CAN_CLOCK at 68, IFLA_CAN_STATE at 76.
  ASSERT_EQ(good[52 + 2], IFLA_LINKINFO);
  ASSERT_EQ(good[76 + 2], IFLA_CAN_STATE);
  const auto with = [&](std::size_t at, std::uint8_t v) {
    Bytes b = good;
    b[at] = v;
    return decode(b).kind;
  };
  EXPECT_EQ(with(0, 15), LinkReplyKind::malformed);     // nlmsg_len below its header
  EXPECT_EQ(with(1, 0x10), LinkReplyKind::malformed);   // nlmsg_len past the datagram
  EXPECT_EQ(with(32, 3), LinkReplyKind::malformed);     // attribute shorter than its header
  EXPECT_EQ(with(33, 0x10), LinkReplyKind::malformed);  // attribute past the message
  EXPECT_EQ(with(64, static_cast<std::uint8_t>(good[64] + 40)), LinkReplyKind::malformed);
  EXPECT_EQ(with(76, 6), LinkReplyKind::malformed);  // IFLA_CAN_STATE with 2 bytes of payload
  // A few bytes after the last message, too few for a header (the answer is taken where it is
  // found, so this needs a datagram without one).
  Bytes tail = newlink(CanLink().state(CAN_STATE_ERROR_PASSIVE), 41);
  tail.insert(tail.end(), {0, 0, 0, 0});
  EXPECT_EQ(decode(tail).kind, LinkReplyKind::malformed);
  Bytes short_ifinfo;  // an RTM_NEWLINK without its ifinfomsg
  {
    Builder b;
    const auto m = b.begin_message(RTM_NEWLINK, 42);
    b.u32(0);
    b.end_message(m);
    short_ifinfo = b.bytes();
  }
  EXPECT_EQ(decode(short_ifinfo).kind, LinkReplyKind::malformed);
}

// Seeded random corruption of real replies: any result is allowed, a crash or a read out of
// bounds (ASan tree) is not; a report's kind stays within its bound.
TEST(NetlinkLinkReport, RandomCorruptionNeverReadsOutOfBounds) {
  std::mt19937 rng(20240611);
  int reports = 0;
  for (const auto& [bytes, size] : {std::pair{kVcan0Up, sizeof kVcan0Up},
                                    std::pair{kSlcanErrorPassive, sizeof kSlcanErrorPassive}}) {
    for (int i = 0; i < 3000; ++i) {
      Bytes b(bytes, bytes + size);
      const int flips = 1 + static_cast<int>(rng() % 8);
      for (int f = 0; f < flips; ++f)
        b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
      b.resize(rng() % (b.size() + 1));
      const LinkReply r = decode_link_reply(b, std::uint32_t{7} + (rng() % 2));
      if (r.kind == LinkReplyKind::report) {
        ++reports;
        EXPECT_LE(r.report.kind().size(), InterfaceReport::kMaxKind);
      }
    }
  }
  EXPECT_GT(reports, 0);  // some corruptions leave a decodable reply: the test reaches the parser
}

TEST(NetlinkLinkReport, TheRequestAsksForOneIndexWithoutStatistics) {
  std::uint8_t buf[64];
  std::memset(buf, 0xAA, sizeof buf);
  ASSERT_EQ(encode_link_request(buf, 0x0102, 0x0A0B0C0D), kLinkRequestSize);
  const std::uint8_t expected[kLinkRequestSize] = {
      40,   0,    0,    0,                 // nlmsg_len
      18,   0,                             // RTM_GETLINK
      1,    0,                             // NLM_F_REQUEST
      0x0D, 0x0C, 0x0B, 0x0A,              // seq
      0,    0,    0,    0,                 // pid: the kernel fills it
      0,    0,    0,    0,                 // ifi_family AF_UNSPEC, pad, ifi_type
      0x02, 0x01, 0,    0,                 // ifi_index
      0,    0,    0,    0,    0, 0, 0, 0,  // ifi_flags, ifi_change
      8,    0,    29,   0,                 // nlattr: 8 bytes, IFLA_EXT_MASK
      8,    0,    0,    0,                 // RTEXT_FILTER_SKIP_STATS
  };
  EXPECT_EQ(0, std::memcmp(buf, expected, sizeof expected));
  EXPECT_EQ(buf[kLinkRequestSize], 0xAA);  // nothing written past it
  std::uint8_t small[kLinkRequestSize - 1];
  EXPECT_EQ(encode_link_request(small, 1, 1), 0u);
}

TEST(NetlinkLinkReport, StateNamesAreThoseOfIpDetailsLink) {
  EXPECT_EQ(can_state_name(CanState::error_active), "error-active");
  EXPECT_EQ(can_state_name(CanState::error_warning), "error-warning");
  EXPECT_EQ(can_state_name(CanState::error_passive), "error-passive");
  EXPECT_EQ(can_state_name(CanState::bus_off), "bus-off");
  EXPECT_EQ(can_state_name(CanState::stopped), "stopped");
  EXPECT_EQ(can_state_name(CanState::sleeping), "sleeping");
}

}  // namespace
