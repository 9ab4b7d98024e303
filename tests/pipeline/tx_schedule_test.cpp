#include "gateway/pipeline/tx_schedule.hpp"

#include <chrono>

#include <gtest/gtest.h>

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace tx_schedule_test {
namespace {

using cgw::can::MessageKind;
using cgw::gateway::Clock;
using cgw::gateway::TxPeriod;
using cgw::gateway::TxSchedule;
using namespace std::chrono_literals;

const Clock::time_point t0{};

TEST(TxSchedule, EachMessageAtItsOwnPeriodWithoutDrift) {
  TxSchedule s(
      {{MessageKind::compass_heading, 100ms, true}, {MessageKind::gateway_health, 1000ms, true}},
      t0);
  int heading = 0, health = 0;
  // Late wake-ups by 7 ms each time must not accumulate: 10 s -> 100 headings, 10 healths.
  for (auto t = t0; t <= t0 + 10s; t += 1ms) {
    for (MessageKind k : s.due(t))
      (k == MessageKind::compass_heading ? heading : health)++;
  }
  EXPECT_EQ(heading, 100);
  EXPECT_EQ(health, 10);
}

TEST(TxSchedule, FirstFrameOnePeriodAfterStart) {
  TxSchedule s({{MessageKind::compass_field, 100ms, true}}, t0);
  EXPECT_TRUE(s.due(t0 + 99ms).empty());
  EXPECT_EQ(s.due(t0 + 100ms).size(), 1u);
  EXPECT_EQ(s.next_deadline(), t0 + 200ms);
}

TEST(TxSchedule, AStallDoesNotCauseABurst) {
  TxSchedule s({{MessageKind::compass_heading, 100ms, true}}, t0);
  EXPECT_EQ(s.due(t0 + 1050ms).size(), 1u);  // ten periods missed: one frame, not ten
  EXPECT_TRUE(s.due(t0 + 1100ms).empty());
  EXPECT_EQ(s.next_deadline(), t0 + 1150ms);
}

TEST(TxSchedule, DisabledAndZeroPeriodEntriesNeverFire) {
  TxSchedule s(
      {{MessageKind::compass_field_raw, 100ms, false}, {MessageKind::compass_field, 0ms, true}},
      t0);
  EXPECT_TRUE(s.due(t0 + 10s).empty());
  EXPECT_EQ(s.next_deadline(), Clock::time_point::max());
}

TEST(TxSchedule, DueListIsInTableOrder) {
  TxSchedule s({{MessageKind::compass_heading, 100ms, true},
                {MessageKind::compass_field, 100ms, true},
                {MessageKind::compass_field_raw, 100ms, true}},
               t0);
  const auto due = s.due(t0 + 100ms);
  ASSERT_EQ(due.size(), 3u);
  EXPECT_EQ(due[0], MessageKind::compass_heading);
  EXPECT_EQ(due[2], MessageKind::compass_field_raw);
}

}  // namespace

}  // namespace tx_schedule_test
