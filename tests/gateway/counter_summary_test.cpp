// Log summaries (gateway/logging/counter_summary.hpp): one line per grown counter per interval,
// never one per event.
#include "gateway/logging/counter_summary.hpp"

#include <gtest/gtest.h>

namespace {

using namespace std::chrono_literals;
using cgw::gateway::CounterSummary;
using cgw::gateway::SummaryCounters;

const CounterSummary::Clock::time_point t0{50s};

// Issue 11, item 3: one info line per command frame (4,700-7,600 lines in 20 s) and one warning
// per error frame. A 20 s flood now gives two summaries per kind of event.
TEST(CounterSummary, LogAmplificationIsOneLinePerIntervalAndKind) {
  CounterSummary s(10s);
  SummaryCounters c;
  std::size_t lines = 0;
  std::vector<std::string> all;
  for (int ms = 0; ms <= 20'000; ms += 100) {  // every TX tick of a 20 s flood
    c.commands_dropped_budget += 350;
    c.can_error_frames += 34;
    c.commands_rejected += 5;
    auto out = s.due(c, t0 + std::chrono::milliseconds(ms));
    lines += out.size();
    all.insert(all.end(), out.begin(), out.end());
  }
  EXPECT_EQ(lines, 6u);
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all[0],
            "35000 CAN command/request frames over their sender's budget, dropped unanswered in "
            "the last 10 s");
  EXPECT_EQ(all[1], "500 CAN commands rejected in the last 10 s");
  EXPECT_EQ(all[2], "3400 CAN error frames received in the last 10 s");
}

TEST(CounterSummary, NothingGrewNothingSaid) {
  CounterSummary s(10s);
  SummaryCounters c;
  c.serial_lines_rejected = 7;  // before the first call: the starting point, not news
  EXPECT_TRUE(s.due(c, t0).empty());
  EXPECT_TRUE(s.due(c, t0 + 10s).empty());
  EXPECT_TRUE(s.due(c, t0 + 30s).empty());
  c.serial_lines_rejected = 9;
  EXPECT_TRUE(s.due(c, t0 + 35s).empty()) << "not before the interval is over";
  const auto out = s.due(c, t0 + 40s);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], "2 serial lines rejected in the last 10 s");
}

}  // namespace
