// compass-ctl on NMEA 2000 / J1939: the gateway found by its NAME among several claims, and the
// tool's own claim (250 ms before commands, moved when a lower NAME takes the address).
#include "tools/compass-ctl/bus_address.hpp"

#include <gtest/gtest.h>

#include "can/candump_format.hpp"
#include "can/netmgmt/iso_name.hpp"

namespace cgw::ctl {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace bus_address_test {
namespace {

namespace nm = can::netmgmt;

// The NAMEs the gateway claimed in docs/nmea2000.md (unique number 12345) and docs/j1939.md.
constexpr std::uint64_t kN2kGateway = 0xC050A000FFC03039;
constexpr std::uint64_t kJ1939Gateway = 0x80008200FFC00063;

std::uint64_t with_identity(std::uint64_t name, std::uint32_t id) {
  auto n = nm::unpack(name);
  n.identity_number = id;
  return nm::pack(n);
}

TEST(BusAddress, GatewayIsTheNameOfItsMakerFunctionAndClass) {
  const auto n2k = make_nmea2000_profile(0, 2046);
  const auto j = make_j1939_profile(0, 2046);
  EXPECT_TRUE(is_gateway_name(kN2kGateway, *n2k->network()));
  EXPECT_TRUE(is_gateway_name(kJ1939Gateway, *j->network()));
  EXPECT_FALSE(is_gateway_name(kJ1939Gateway, *n2k->network()));  // function 130, not 160
  auto other = nm::unpack(kN2kGateway);
  other.manufacturer_code = 137;  // another maker's heading sensor
  EXPECT_FALSE(is_gateway_name(nm::pack(other), *n2k->network()));
  EXPECT_FALSE(is_gateway_name(kN2kGateway, *make_nmea2000_profile(0, 1857)->network()));
}

TEST(BusAddress, DiscoveryChoosesTheGatewayAmongSeveralClaims) {
  const auto p = make_nmea2000_profile(0, 2046);
  auto plotter = nm::unpack(kN2kGateway);
  plotter.manufacturer_code = 1851;
  plotter.function = 130;
  const std::vector<ClaimSeen> claims{{10, nm::pack(plotter)}, {35, kN2kGateway}, {0, 0x1234}};
  const auto found = gateways_among(claims, *p->network());
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], (ClaimSeen{35, kN2kGateway}));

  // The same gateway moved (its later claim counts), a second one, one that cannot claim.
  const auto second = with_identity(kN2kGateway, 777);
  const auto third = with_identity(kN2kGateway, 778);
  const std::vector<ClaimSeen> more{
      {35, kN2kGateway}, {36, second}, {40, kN2kGateway}, {37, third}, {254, third}};
  const auto two = gateways_among(more, *p->network());
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0], (ClaimSeen{36, second}));
  EXPECT_EQ(two[1], (ClaimSeen{40, kN2kGateway}));
}

TEST(BusAddress, ClaimAndRequestFramesOnTheWire) {
  const auto c =
      claim_in(can::parse_candump_line("(0.0) vcan0 18EEFF80#6300C0FF00820080").record.frame);
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, (ClaimSeen{128, kJ1939Gateway}));
  // A request for 60928 from the null address to everybody, as discovery sends it.
  EXPECT_EQ(can::format_log_frame(request_frame(60928, 254)), "18EAFFFE#00EE00");
  EXPECT_EQ(claim_request_in(request_frame(60928, 254)), std::optional<std::uint8_t>{255});
  EXPECT_FALSE(claim_request_in(request_frame(126993, 254, 35)));
}

TEST(BusAddress, ToolNameIsSelfConfigurableWithTheProfilesFunction) {
  const auto j = make_j1939_profile(128, 2046);
  const auto n = nm::unpack(tool_name(*j->network(), 0xABCDEF));
  EXPECT_EQ(n.identity_number, 0xABCDEFu & nm::kIdentityNumberMask);
  EXPECT_EQ(n.function, 129);  // off-board diagnostic-service tool
  EXPECT_EQ(n.industry_group, 0);
  EXPECT_TRUE(n.arbitrary_address_capable);
  EXPECT_FALSE(is_gateway_name(tool_name(*j->network(), 1), *j->network()));
}

TEST(BusAddress, ToolClaimStandsAfter250msThenCommandsMaySend) {
  const auto p = make_nmea2000_profile(35, 2046);
  const auto name = tool_name(*p->network(), 42);
  ToolClaim claim(*p->network(), name, 249);
  const auto sent = claim.start(10.0);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(claim_in(sent[0]), (ClaimSeen{249, name}));
  EXPECT_FALSE(claim.address());  // never send from an unclaimed address
  ASSERT_TRUE(claim.next_wakeup_s());
  EXPECT_NEAR(*claim.next_wakeup_s(), 10.25, 1e-6);
  claim.on_tick(10.2);
  EXPECT_FALSE(claim.address());
  claim.on_tick(10.25);
  EXPECT_EQ(claim.address(), std::optional<std::uint8_t>{249});
  // A request for claims is answered with ours.
  const auto answer = claim.on_frame(request_frame(60928, 254), 11.0);
  ASSERT_EQ(answer.size(), 1u);
  EXPECT_EQ(claim_in(answer[0]), (ClaimSeen{249, name}));
}

TEST(BusAddress, ToolMovesWhenALowerNameTakesItsAddressSkippingTheGateways) {
  const auto p = make_j1939_profile(128, 2046);
  const auto name = tool_name(*p->network(), 42);
  ToolClaim claim(*p->network(), name, 249);
  claim.learn({128, kJ1939Gateway}, 0.0);
  claim.start(0.0);
  // A lower NAME (higher priority) claims 249: the tool moves to the first free address of the
  // self-configurable range, which is not the gateway's 128.
  const auto moved = claim.on_frame(
      can::parse_candump_line("(0.0) vcan0 18EEFFF9#0100000000000000").record.frame, 0.1);
  ASSERT_EQ(moved.size(), 1u);
  EXPECT_EQ(claim_in(moved[0]), (ClaimSeen{129, name}));
  claim.on_tick(0.3);
  EXPECT_FALSE(claim.address());  // 250 ms from the new claim
  claim.on_tick(0.35);
  EXPECT_EQ(claim.address(), std::optional<std::uint8_t>{129});
  // A higher NAME contesting 129 is answered with our claim; we keep it.
  const auto defended = claim.on_frame(
      can::parse_candump_line("(0.0) vcan0 18EEFF81#FFFFFFFFFFFFFFFF").record.frame, 0.5);
  ASSERT_EQ(defended.size(), 1u);
  EXPECT_EQ(claim_in(defended[0]), (ClaimSeen{129, name}));
  EXPECT_EQ(claim.address(), std::optional<std::uint8_t>{129});
}

}  // namespace
}  // namespace bus_address_test

}  // namespace cgw::ctl
