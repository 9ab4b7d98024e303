// Rate of turn from the heading stream (gateway/pipeline/rate_of_turn.hpp): exact for a steady
// turn across 0/360 in both directions, unknown without two samples in the window, the lag of a
// rate step, the noise reduction the header states, and the true rate through a gateway's stalls.
#include "gateway/pipeline/rate_of_turn.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace rate_of_turn_test {
namespace {

using cgw::gateway::RateOfTurn;
using namespace std::chrono_literals;
const RateOfTurn::Clock::time_point t0{std::chrono::seconds(1000)};

double wrap(double d) {
  d = std::fmod(d, 360.0);
  return d < 0 ? d + 360.0 : d;
}

TEST(RateOfTurn, UnknownUntilTwoSamples) {
  RateOfTurn r;
  EXPECT_FALSE(r.rate_deg_s(t0));
  r.add(10.0, t0);
  EXPECT_FALSE(r.rate_deg_s(t0));
  r.add(11.0, t0 + 100ms);
  ASSERT_TRUE(r.rate_deg_s(t0 + 100ms));
  EXPECT_NEAR(*r.rate_deg_s(t0 + 100ms), 10.0, 1e-9);
}

TEST(RateOfTurn, SteadyTurnAcrossNorthIsExactBothWays) {
  for (double rate : {25.0, -25.0, 3.0, -170.0}) {
    RateOfTurn r;
    for (int i = 0; i < 50; ++i) {
      r.add(wrap(350.0 + rate * i * 0.1), t0 + i * 100ms);
    }
    const auto got = r.rate_deg_s(t0 + 49 * 100ms);
    ASSERT_TRUE(got) << rate;
    EXPECT_NEAR(*got, rate, 1e-9) << rate;
  }
}

TEST(RateOfTurn, AGapLongerThanTheWindowMakesItUnknown) {
  RateOfTurn r(500ms);
  r.add(0.0, t0);
  r.add(1.0, t0 + 100ms);
  EXPECT_TRUE(r.rate_deg_s(t0 + 300ms));
  EXPECT_FALSE(r.rate_deg_s(t0 + 700ms));  // the newest sample is older than the window
  r.add(5.0, t0 + 2s);
  EXPECT_FALSE(r.rate_deg_s(t0 + 2s));  // only one sample within the window
  r.add(6.0, t0 + 2s + 100ms);
  EXPECT_NEAR(*r.rate_deg_s(t0 + 2s + 100ms), 10.0, 1e-9);
}

TEST(RateOfTurn, OutOfOrderAndNonFiniteSamplesAreIgnored) {
  RateOfTurn r;
  r.add(0.0, t0);
  r.add(1.0, t0 + 100ms);
  r.add(50.0, t0 + 50ms);
  r.add(std::nan(""), t0 + 150ms);
  EXPECT_NEAR(*r.rate_deg_s(t0 + 100ms), 10.0, 1e-9);
}

TEST(RateOfTurn, ARateStepIsFollowedWithinOneWindow) {
  // 0 deg/s, then 20 deg/s from t = 10 s: one window after the step every sample in the window
  // is on the new slope, so the estimate has fully followed it.
  RateOfTurn r(500ms);
  double h = 0.0;
  for (int i = 0; i <= 100; ++i)
    r.add(h, t0 + i * 100ms);
  EXPECT_NEAR(*r.rate_deg_s(t0 + 10s), 0.0, 1e-9);
  for (int i = 1; i <= 10; ++i) {
    h += 2.0;
    r.add(h, t0 + 10s + i * 100ms);
  }
  EXPECT_NEAR(*r.rate_deg_s(t0 + 11s), 20.0, 1e-9);
}

TEST(RateOfTurn, NoiseFallsAsTheHeaderStates) {
  // 10 Hz samples, 0.5 s window (N = 5), heading noise 0.1 deg: sigma_rate ~ 0.1*sqrt(12/5)/0.5.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  RateOfTurn r(500ms);
  double sum2 = 0;
  int n = 0;
  for (int i = 0; i < 5000; ++i) {
    const auto t = t0 + i * 100ms;
    r.add(wrap(5.0 * i * 0.1 + noise(rng)), t);
    if (i > 10) {
      const double e = *r.rate_deg_s(t) - 5.0;
      sum2 += e * e;
      ++n;
    }
  }
  const double sigma = std::sqrt(sum2 / n);
  // The slope over 5 samples spanning 0.4 s: sigma/sqrt(sum (t - mean)^2) = 0.1/sqrt(0.1).
  EXPECT_NEAR(sigma, 0.1 / std::sqrt(0.1), 0.03);
}

TEST(RateOfTurn, QueuedLinesAfterAStallAreNotAHugeRate_CiE2eN2kCanboatjs477DegS) {
  // The bug: e2e_E2eN2kCanboatjs (cold CI, two UML tests and two builds beside the gateway) saw
  // 127251 at 477 deg/s in a steady 10 deg/s turn, and the median off by 1.2 deg/s: the slope was
  // over arrival times, and after a stall the queued lines arrive within a millisecond. Here a
  // 10 Hz turn at 10 deg/s with a stall of 150..450 ms every 2 s, the queued lines arriving 1 ms
  // apart at its end, and the rate asked after every line: always the true rate.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> stall_ms(150, 450);
  RateOfTurn r(500ms);
  RateOfTurn::Clock::time_point busy_until{}, last_arrival{};
  int asked = 0;
  for (int k = 0; k < 600; ++k) {
    const auto sample = t0 + k * 100ms;
    if (k % 20 == 10) busy_until = sample + std::chrono::milliseconds(stall_ms(rng));
    auto arrival = sample;
    if (arrival < busy_until) arrival = busy_until + (k % 20 - 10) * 1ms;
    arrival = std::max(arrival, last_arrival);  // a line is never read before the one before it
    last_arrival = arrival;
    r.add(wrap(10.0 * k * 0.1), arrival);
    if (const auto rate = r.rate_deg_s(arrival)) {
      EXPECT_NEAR(*rate, 10.0, 1e-6) << k;
      ++asked;
    }
  }
  EXPECT_GT(asked, 550);
}

TEST(RateOfTurn, CloseToTheTruthUnderRandomDelaysAndStalls) {
  // 10 Hz at 10 deg/s for 2,000 s; every line delayed (exponential, mean 10 ms) and 2 % of the
  // lines start a stall of 100..450 ms. Timed by arrival, the same stream gave a median error of
  // 0.20 deg/s, 95th percentile 6.3 and a maximum of 985 deg/s; from the recovered sample times
  // 0.11, 0.78 and 58.
  std::mt19937 rng(5);
  std::exponential_distribution<double> delay_ms(1.0 / 10.0);
  std::bernoulli_distribution stalls(0.02);
  std::uniform_int_distribution<int> stall_ms(100, 450);
  RateOfTurn r(500ms);
  RateOfTurn::Clock::time_point busy_until{}, last_arrival{};
  std::vector<double> err;
  for (int k = 0; k < 20000; ++k) {
    const auto sample = t0 + k * 100ms;
    if (stalls(rng)) busy_until = sample + std::chrono::milliseconds(stall_ms(rng));
    auto arrival = sample + std::chrono::microseconds(static_cast<long>(delay_ms(rng) * 1000));
    arrival = std::max({arrival, busy_until, last_arrival});
    last_arrival = arrival;
    r.add(wrap(10.0 * k * 0.1), arrival);
    if (const auto rate = r.rate_deg_s(arrival)) err.push_back(std::fabs(*rate - 10.0));
  }
  ASSERT_GT(err.size(), 19000u);
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 0.15);
  EXPECT_LT(err[err.size() * 95 / 100], 1.0);
  EXPECT_LT(err[err.size() * 99 / 100], 4.0);
}

}  // namespace

}  // namespace rate_of_turn_test
