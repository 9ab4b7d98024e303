#include "gateway/persistence/utc_time_text.hpp"

#include <chrono>

#include <gtest/gtest.h>

namespace cgw::gateway {
namespace {

using namespace std::chrono;

TEST(UtcTimeText, FormatsWholeSecondsOfUtc) {
  EXPECT_EQ(format_utc(system_clock::time_point{}), "1970-01-01T00:00:00Z");
  const auto t = sys_days{2024y / 2 / 29} + 23h + 59min + 58s + 999ms;
  EXPECT_EQ(format_utc(t), "2024-02-29T23:59:58Z");
  EXPECT_EQ(format_utc(system_clock::time_point{} - 1s), "1969-12-31T23:59:59Z");
}

TEST(UtcTimeText, ParsesWhatItFormats) {
  const auto t = sys_days{2031y / 12 / 31} + 1h + 2min + 3s;
  EXPECT_EQ(parse_utc(format_utc(t)), system_clock::time_point(t));
}

TEST(UtcTimeText, RejectsEverythingElse) {
  for (const char* bad :
       {"", "2024-02-30T00:00:00Z", "2023-02-29T00:00:00Z", "2024-13-01T00:00:00Z",
        "2024-01-01T24:00:00Z", "2024-01-01T00:60:00Z", "2024-01-01T00:00:60Z",
        "2024-01-01 00:00:00Z", "2024-01-01T00:00:00", "2024-01-01T00:00:00.5Z",
        "2024-01-01T00:00:00+01:00", "2024-1-01T00:00:00Z", "+024-01-01T00:00:00Z"}) {
    EXPECT_FALSE(parse_utc(bad).has_value()) << bad;
  }
}

}  // namespace
}  // namespace cgw::gateway
