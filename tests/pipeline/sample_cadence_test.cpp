// Sample times recovered from line arrivals (gateway/pipeline/sample_cadence.hpp): a healthy
// stream keeps its arrival times, a stall's queued lines get their sample times back, a gap longer
// than the horizon restarts at the arrival, a change of the output rate is learnt, a lost line
// costs at most one period for at most the horizon, and no stamp is ever later than its arrival.
#include "gateway/pipeline/sample_cadence.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace sample_cadence_test {
namespace {

using cgw::gateway::SampleCadence;
using namespace std::chrono_literals;
using TP = SampleCadence::Clock::time_point;
const TP t0{std::chrono::seconds(1000)};

TEST(SampleCadence, ARegularStreamKeepsItsArrivalTimes) {
  SampleCadence c;
  for (int k = 0; k < 100; ++k) {
    const TP a = t0 + k * 100ms;
    EXPECT_EQ(c.stamp(a), a) << k;
  }
  ASSERT_TRUE(c.period());
  EXPECT_EQ(*c.period(), 100ms);
}

TEST(SampleCadence, NoPeriodUntilThreeIntervals) {
  SampleCadence c;
  EXPECT_FALSE(c.period());
  for (int k = 0; k < 3; ++k)
    c.stamp(t0 + k * 100ms);
  EXPECT_FALSE(c.period());  // two intervals
  c.stamp(t0 + 300ms);
  EXPECT_TRUE(c.period());
}

TEST(SampleCadence, TheLinesQueuedInAStallGetTheirSampleTimesBack) {
  // 10 Hz; the gateway stalls for 0.35 s after line 20: lines 21..23 arrive within 2 ms at the
  // end of the stall (when line 23 was due anyway), then the stream goes on.
  SampleCadence c;
  for (int k = 0; k <= 20; ++k)
    c.stamp(t0 + k * 100ms);
  const TP end_of_stall = t0 + 2350ms;
  for (int k = 21; k <= 23; ++k) {
    const TP a = end_of_stall + (k - 21) * 1ms;
    EXPECT_EQ(c.stamp(a), t0 + k * 100ms) << k;
  }
  for (int k = 24; k < 40; ++k)
    EXPECT_EQ(c.stamp(t0 + k * 100ms), t0 + k * 100ms) << k;
}

TEST(SampleCadence, JitterIsTakenOutAndNoStampIsLaterThanItsArrival) {
  // Delays of 0..5 ms (uniform) on a 20 Hz stream: the stamps follow the least-delayed lines, so
  // they are within the jitter of the sample times, never after the arrival, never backwards.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> delay_us(0, 5000);
  SampleCadence c;
  TP last{};
  double worst_ms = 0;
  for (int k = 0; k < 2000; ++k) {
    const TP sample = t0 + k * 50ms;
    const TP a = sample + std::chrono::microseconds(delay_us(rng));
    const TP s = c.stamp(a).value();
    EXPECT_LE(s, a);
    EXPECT_GE(s, last);
    last = s;
    if (k > 20)
      worst_ms = std::max(worst_ms,
                          std::abs(std::chrono::duration<double, std::milli>(s - sample).count()));
  }
  // Arrival times are off by up to 5 ms, and so are the stamps, but the other way can happen too:
  // the period is the median of intervals that carry the jitter of two arrivals each, and an
  // anchor k lines back multiplies its error by k. Bounded by the jitter all the same.
  EXPECT_LT(worst_ms, 5.0);
}

TEST(SampleCadence, AGapLongerThanTheHorizonRestartsAtTheArrival) {
  SampleCadence c(1s);
  for (int k = 0; k < 20; ++k)
    c.stamp(t0 + k * 100ms);
  // The sensor is silent for 3 s: nothing within the horizon anchors the next line.
  const TP back = t0 + 1900ms + 3s;
  EXPECT_EQ(c.stamp(back), back);
  EXPECT_EQ(c.stamp(back + 100ms), back + 100ms);
}

TEST(SampleCadence, ASlowerOutputRateIsLearntWithinThreeLines) {
  SampleCadence c;
  TP a = t0;
  for (int k = 0; k < 30; ++k, a += 50ms)
    c.stamp(a);  // 20 Hz
  // Now 10 Hz: with the old period the anchors put the first new lines early, until the median
  // of the last 5 intervals turns (3 lines).
  int moved = 0;
  for (int k = 0; k < 30; ++k, a += 100ms) {
    const TP s = c.stamp(a).value();
    EXPECT_LE(s, a);
    if (s != a) ++moved;
  }
  EXPECT_LE(moved, 3);
  EXPECT_EQ(*c.period(), 100ms);
  // And back to 20 Hz: a shorter interval than the period never moves a stamp.
  for (int k = 0; k < 30; ++k, a += 50ms)
    EXPECT_EQ(c.stamp(a), a);
}

TEST(SampleCadence, ALostLineCostsAtMostOnePeriodForAtMostTheHorizon) {
  SampleCadence c(1s);
  for (int k = 0; k < 30; ++k)
    c.stamp(t0 + k * 100ms);
  // Line 30 is lost (a checksum error). Lines 31.. are counted one short from the anchors
  // before the loss, so they are stamped one period early until those leave the horizon.
  for (int k = 31; k < 50; ++k) {
    const TP a = t0 + k * 100ms;
    const TP s = c.stamp(a).value();
    EXPECT_GE(s, a - 100ms) << k;
    EXPECT_LE(s, a) << k;
    if (a - (t0 + 29 * 100ms) >= 1s) {
      EXPECT_EQ(s, a) << k;
    }
  }
}

TEST(SampleCadence, AnEarlierArrivalHasNoStampAndIsForgotten) {
  SampleCadence c;
  for (int k = 0; k < 10; ++k)
    c.stamp(t0 + k * 100ms);
  EXPECT_FALSE(c.stamp(t0 + 50ms));
  EXPECT_EQ(c.stamp(t0 + 1000ms), t0 + 1000ms);
  EXPECT_EQ(*c.period(), 100ms);
}

TEST(SampleCadence, ResetForgetsTheStream) {
  SampleCadence c;
  for (int k = 0; k < 10; ++k)
    c.stamp(t0 + k * 100ms);
  c.reset();
  EXPECT_FALSE(c.period());
  EXPECT_EQ(c.stamp(t0 + 1050ms), t0 + 1050ms);
}

}  // namespace

}  // namespace sample_cadence_test
