// Rate of turn from the heading stream (gateway/pipeline/rate_of_turn.hpp): exact for a steady
// turn across 0/360 in both directions, unknown without two samples in the window, the lag of a
// rate step, and the noise reduction the header states.
#include "gateway/pipeline/rate_of_turn.hpp"

#include <cmath>
#include <random>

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

}  // namespace

}  // namespace rate_of_turn_test
