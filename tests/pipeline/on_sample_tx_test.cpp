// Send-on-sample (gateway/pipeline/on_sample_tx.hpp): every sample of a jittery device at the
// cap goes out on arrival; faster input is decimated keeping the latest; silence gives
// not-available frames at the nominal period, the first one late enough not to pre-empt a late
// sample.
#include "gateway/pipeline/on_sample_tx.hpp"

#include <gtest/gtest.h>

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace on_sample_tx_test {
namespace {

using namespace std::chrono_literals;
using cgw::gateway::OnSampleTx;
using Clock = OnSampleTx::Clock;

const Clock::time_point t0{10s};

// Issue 12: with the fixed schedule a sample waited 0 to one period for its tick (p50 55 ms at
// 10 Hz). On sample, a 10 Hz device with +-5 ms of jitter capped at 10 Hz: all on arrival.
TEST(OnSampleTx, ASampleGoesOutWhenItArrivesEvenWithTheDevicesJitter) {
  OnSampleTx tx({.min_interval = 100ms, .nominal = 100ms}, t0);
  auto t = t0 + 3ms;
  for (int i = 0; i < 1000; ++i) {
    EXPECT_TRUE(tx.on_sample(t)) << "line " << i;
    t += (i % 2 == 0) ? 95ms : 105ms;
  }
}

TEST(OnSampleTx, FasterInputIsDecimatedToTheCapKeepingTheLatest) {
  OnSampleTx tx({.min_interval = 100ms, .nominal = 100ms}, t0);
  int sent_on_arrival = 0;
  int sent_held = 0;
  auto t = t0;
  const auto end = t0 + 10s;
  while (t < end) {
    // Any wakeup that falls before the next sample is served first, as the timer would.
    while (tx.next_wakeup() <= t) {
      if (tx.due(tx.next_wakeup())) ++sent_held;
    }
    if (tx.on_sample(t)) ++sent_on_arrival;
    t += 10ms;  // 100 Hz
  }
  const int total = sent_on_arrival + sent_held;
  EXPECT_GE(total, 100);
  EXPECT_LE(total, 102) << "the cap holds over 10 s (a burst of two at most)";
  EXPECT_GT(sent_held, 0) << "held samples are sent when they conform";
}

TEST(OnSampleTx, AHeldSampleIsSentWhenItConformsNotDropped) {
  OnSampleTx tx({.min_interval = 100ms, .nominal = 100ms}, t0);
  EXPECT_TRUE(tx.on_sample(t0));
  EXPECT_TRUE(tx.on_sample(t0 + 1ms)) << "the burst of two";
  EXPECT_FALSE(tx.on_sample(t0 + 2ms));
  EXPECT_TRUE(tx.holding());
  EXPECT_EQ(tx.next_wakeup(), t0 + 100ms);
  EXPECT_FALSE(tx.due(t0 + 99ms));
  EXPECT_TRUE(tx.due(t0 + 100ms));
  EXPECT_FALSE(tx.holding());
}

TEST(OnSampleTx, SilenceGivesNotAvailableAtTheNominalPeriodTheFirstLate) {
  OnSampleTx tx({.min_interval = 10ms, .nominal = 100ms}, t0);
  EXPECT_TRUE(tx.on_sample(t0));
  EXPECT_EQ(tx.next_wakeup(), t0 + 150ms) << "a sample 105 ms late still comes first";
  EXPECT_FALSE(tx.due(t0 + 149ms));
  EXPECT_TRUE(tx.due(t0 + 150ms));
  EXPECT_EQ(tx.next_wakeup(), t0 + 250ms) << "then one per nominal period";
  EXPECT_TRUE(tx.due(t0 + 250ms));
  EXPECT_TRUE(tx.on_sample(t0 + 260ms));
  EXPECT_EQ(tx.next_wakeup(), t0 + 410ms);
}

TEST(OnSampleTx, ACapBelowTheNominalRateStretchesLiveness) {
  OnSampleTx tx({.min_interval = 1s, .nominal = 100ms}, t0);
  EXPECT_TRUE(tx.on_sample(t0));
  EXPECT_EQ(tx.next_wakeup(), t0 + 1500ms) << "never above the cap";
}

// Issue 12's 100 Hz run on sample with a 100 Hz cap put 1 line of 1725 off the bus: after a
// stall of the host the lines queued meanwhile came in one read, the third of them was held by
// a burst of two and replaced by the next line before it conformed. A stall of up to 100 ms now
// passes whole.
TEST(OnSampleTx, LinesQueuedDuringAStallOfTheReaderAllGoOutAtTheCap) {
  OnSampleTx tx({.min_interval = 10ms, .nominal = 10ms}, t0);
  auto t = t0;
  for (int i = 0; i < 100; ++i, t += 10ms)
    ASSERT_TRUE(tx.on_sample(t)) << "steady line " << i;
  // 90 ms of nothing, then the 9 lines written meanwhile and the one due now, in one read.
  t += 90ms;
  for (int i = 0; i < 10; ++i)
    EXPECT_TRUE(tx.on_sample(t)) << "queued line " << i;
  for (int i = 0; i < 100; ++i) {
    t += 10ms;
    EXPECT_TRUE(tx.on_sample(t)) << "line " << i << " after the stall";
  }
}

TEST(OnSampleTx, TheBurstToleranceDoesNotRaiseTheLongRunRate) {
  OnSampleTx tx({.min_interval = 10ms, .nominal = 10ms}, t0);
  int sent = 0;
  auto t = t0;
  const auto end = t0 + 10s;
  for (; t < end; t += 1ms) {  // 1 kHz into a 100 Hz cap
    while (tx.next_wakeup() <= t)
      if (tx.due(tx.next_wakeup())) ++sent;
    if (tx.on_sample(t)) ++sent;
  }
  EXPECT_GE(sent, 1000);
  EXPECT_LE(sent, 1000 + 11) << "(10 s + 100 ms) x 100 Hz + 1";
}

}  // namespace

}  // namespace on_sample_tx_test
