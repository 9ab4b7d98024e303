// The per-source command budget (gateway/profiles/command_budget.hpp): a burst, then the rate;
// one sender's flood never eats another sender's budget; the excess is counted.
#include "gateway/profiles/command_budget.hpp"

#include <gtest/gtest.h>

#include "gateway/profiles/network_profile.hpp"

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace command_budget_test {
namespace {

using namespace std::chrono_literals;
using cgw::gateway::profiles::CommandBudget;
using cgw::gateway::profiles::kUnaddressedSource;
using Clock = CommandBudget::Clock;

const Clock::time_point t0{100s};

int admitted_in(CommandBudget& b, std::uint16_t source, Clock::time_point from,
                Clock::duration span, Clock::duration step) {
  int n = 0;
  for (auto t = from; t < from + span; t += step)
    n += b.admit(source, t) ? 1 : 0;
  return n;
}

// Issue 11, item 1: 3,500 frames/s on the command ID from one sender were each decoded,
// answered and logged. Under the budget one second of such a flood gets burst + rate answers.
TEST(CommandBudget, ACommandFloodIsCutToTheBudgetAndCounted) {
  CommandBudget b({.rate_per_s = 50.0, .burst = 20});
  const int n = admitted_in(b, 0xF9, t0, 1s, std::chrono::microseconds(286));  // ~3,500/s
  EXPECT_GE(n, 20 + 49);
  EXPECT_LE(n, 20 + 51);
  EXPECT_EQ(b.admitted(), static_cast<std::uint64_t>(n));
  EXPECT_EQ(b.admitted() + b.dropped(), 3497u);
  // The next second of flood: the rate only (the burst is spent).
  const int next = admitted_in(b, 0xF9, t0 + 1s, 1s, std::chrono::microseconds(286));
  EXPECT_GE(next, 49);
  EXPECT_LE(next, 51);
}

TEST(CommandBudget, OneSendersFloodLeavesOthersTheirBudget) {
  CommandBudget b;
  admitted_in(b, 0x22, t0, 1s, 100us);
  const auto last = t0 + 1s - 100us;  // the flood's last frame
  EXPECT_TRUE(b.admit(0xF9, last)) << "a tool at another address still gets through";
  EXPECT_TRUE(b.admit(kUnaddressedSource, last));
  EXPECT_FALSE(b.admit(0x22, last)) << "the flooder's bucket is empty";
}

TEST(CommandBudget, AQuietSenderGetsItsBurstBackButNoMore) {
  CommandBudget b({.rate_per_s = 10.0, .burst = 5});
  EXPECT_EQ(admitted_in(b, 1, t0, 1ms, 10us), 5);
  // After 10 s of silence the bucket holds the burst, not 100 tokens.
  EXPECT_EQ(admitted_in(b, 1, t0 + 10s, 1ms, 10us), 5);
}

TEST(CommandBudget, AClockThatGoesBackwardsMintsNoTokens) {
  CommandBudget b({.rate_per_s = 10.0, .burst = 1});
  EXPECT_TRUE(b.admit(7, t0));
  EXPECT_FALSE(b.admit(7, t0 - 5s));
  EXPECT_FALSE(b.admit(7, t0));
  EXPECT_TRUE(b.admit(7, t0 + 100ms));
}

TEST(CommandBudget, RateZeroMeansUnlimited) {
  CommandBudget b({.rate_per_s = 0.0, .burst = 1});
  EXPECT_EQ(admitted_in(b, 3, t0, 1s, 1ms), 1000);
  EXPECT_EQ(b.dropped(), 0u);
}

}  // namespace

}  // namespace command_budget_test
