// decide_request: the whole table (global / to us / to another node) x (supported / not) x
// (address / none), and the 60928 rule.
#include "can/netmgmt/request_policy.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace cgw::can::netmgmt {
namespace {

constexpr std::array<std::uint32_t, 3> kSupported{127250, 127257, 126996};
constexpr std::uint8_t kUs = 35;

std::string text(const RequestDecision& d) {
  if (const auto* a = std::get_if<Answer>(&d)) return "answer " + std::to_string(a->pgn);
  if (const auto* n = std::get_if<Nack>(&d)) return "nack " + std::to_string(n->pgn);
  return "ignore";
}

struct Row {
  std::uint32_t pgn;
  std::uint8_t destination;
  std::optional<std::uint8_t> own;
  std::string expected;
};

TEST(netmgmt_RequestPolicy, Table) {
  const Row rows[] = {
      {127250, kGlobalAddress, kUs, "answer 127250"},  // global, supported
      {127250, kUs, kUs, "answer 127250"},             // to us, supported
      {130306, kGlobalAddress, kUs, "ignore"},         // global, unsupported: no NACK
      {130306, kUs, kUs, "nack 130306"},               // to us, unsupported
      {127250, 36, kUs, "ignore"},                     // to another node
      {130306, 36, kUs, "ignore"},
      {127250, kGlobalAddress, std::nullopt, "ignore"},  // no address: we send nothing
      {127250, kUs, std::nullopt, "ignore"},
      {127250, kNullAddress, kUs, "ignore"},  // 254 is nobody's address
      // 60928 is always supported and the claimer answers it, even without an address.
      {kPgnAddressClaim, kGlobalAddress, kUs, "answer 60928"},
      {kPgnAddressClaim, kUs, kUs, "answer 60928"},
      {kPgnAddressClaim, kGlobalAddress, std::nullopt, "answer 60928"},
      {kPgnAddressClaim, 36, kUs, "ignore"},
  };
  for (const Row& r : rows) {
    EXPECT_EQ(text(decide_request(r.pgn, r.destination, r.own, kSupported)), r.expected)
        << "pgn " << r.pgn << " to " << int{r.destination} << " own "
        << (r.own ? std::to_string(*r.own) : "none");
  }
}

TEST(netmgmt_RequestPolicy, AddressClaimNeverNackedEvenIfNotListed) {
  const std::array<std::uint32_t, 0> none{};
  EXPECT_EQ(decide_request(kPgnAddressClaim, kUs, kUs, none), RequestDecision{Answer{60928}});
  EXPECT_EQ(decide_request(59904, kUs, kUs, none), RequestDecision{Nack{59904}});
}

static_assert(decide_request(127250, kGlobalAddress, kUs, kSupported) ==
              RequestDecision{Answer{127250}});

}  // namespace
}  // namespace cgw::can::netmgmt
