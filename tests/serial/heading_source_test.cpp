// The heading-source lock (gateway/serial/heading_source.hpp): one source of heading on a line
// that carries several, as an NMEA 0183 multiplexer's does (issue 11, item 8), with the real
// multiplexer log of signalk-server (tests/data/serial/logs/n2kd-183-merrimac.nmea).
#include "gateway/serial/heading_source.hpp"

#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gateway/serial/protocol.hpp"
#include "tests/serial/log_lines.hpp"

namespace cgw::serial::test {
namespace {

using namespace std::chrono_literals;
using Kind = HeadingSourceEvent::Kind;
using Why = HeadingSourceEvent::Why;

CompassSample heading_from(std::string_view source, double heading, Clock::duration at = {},
                           bool tilt = false) {
  CompassSample s;
  s.arrival = Clock::time_point{} + at;
  s.source = SourceId::of(source);
  s.heading_sensor_deg = heading;
  if (tilt) {
    s.pitch_sensor_deg = 1.0;
    s.roll_sensor_deg = -2.0;
  }
  return s;
}

HeadingSourceSetting setting(std::string_view name) {
  const auto s = heading_source_from_name(name);
  EXPECT_TRUE(s) << name;
  return s.value_or(HeadingSourceSetting{});
}

TEST(HeadingSourceSetting, NamesRoundTripAndBadOnesAreRefused) {
  EXPECT_EQ(setting("auto").mode, HeadingSourceMode::first_seen);
  EXPECT_EQ(setting("any").mode, HeadingSourceMode::any);
  EXPECT_EQ(setting("HCHDG").mode, HeadingSourceMode::fixed);
  EXPECT_EQ(setting("HCHDG").fixed.view(), "HCHDG");
  for (const char* n : {"auto", "any", "HCHDG", "04HDM", "PTNTHPR", "24"}) {
    EXPECT_EQ(heading_source_name(setting(n)), n);
  }
  for (const char* bad : {"", "H", "hchdg", "HC HDG", "$HCHDG", "TOOLONGADDR", "Auto", "none"}) {
    EXPECT_FALSE(heading_source_from_name(bad)) << bad;
  }
  EXPECT_EQ(HeadingSourceSetting{}.mode, HeadingSourceMode::first_seen) << "the default is auto";
}

TEST(HeadingSourceLock, FirstSeenIsUsedAndEachOtherSourceIsReportedOnce) {
  HeadingSourceLock lock;
  auto v = lock.admit(heading_from("24HDG", 182.1));
  EXPECT_TRUE(v.use);
  EXPECT_EQ(v.event,
            (HeadingSourceEvent{Kind::locked, Why::first_seen, SourceId::of("24HDG"), {}}));
  v = lock.admit(heading_from("04HDM", 186.5, 100ms));
  EXPECT_FALSE(v.use);
  EXPECT_EQ(v.event, (HeadingSourceEvent{Kind::ignored, Why::not_used, SourceId::of("04HDM"),
                                         SourceId::of("24HDG")}));
  EXPECT_EQ(describe(*v.event),
            "heading source: 04HDM ignored, the heading comes from 24HDG only (its lines count as "
            "rejected: other_heading_source)");
  // Once per source: no log line per line.
  v = lock.admit(heading_from("04HDM", 186.5, 200ms));
  EXPECT_FALSE(v.use);
  EXPECT_FALSE(v.event);
  v = lock.admit(heading_from("24HDG", 182.0, 300ms));
  EXPECT_TRUE(v.use);
  EXPECT_FALSE(v.event);
  ASSERT_TRUE(lock.locked());
  EXPECT_EQ(lock.locked()->view(), "24HDG");
}

TEST(HeadingSourceLock, OneCompassSendingHdgAndHdtGivesOneReference) {
  // compass-sim --protocol nmea (and an HMR3000 with a variation) sends HDG (magnetic) and HDT
  // (true) of one heading: used together the published reference would flip every line.
  HeadingSourceLock lock;
  CompassSample hdt = heading_from("HCHDT", 26.5, 10ms);
  hdt.heading_reference = HeadingReference::true_north;
  EXPECT_TRUE(lock.admit(heading_from("HCHDG", 30.0)).use);
  EXPECT_FALSE(lock.admit(hdt).use);
  EXPECT_FALSE(lock.admit(heading_from("HCHDM", 30.0, 20ms)).use);
}

TEST(HeadingSourceLock, ASourceWithPitchAndRollReplacesAHeadingOnlyOneOnce) {
  // An HMR3000 sends HDG and PTNTHPR (heading, pitch, roll): whichever comes first after the
  // port opens, the lock ends on PTNTHPR, and stays there.
  HeadingSourceLock lock;
  EXPECT_TRUE(lock.admit(heading_from("HCHDG", 85.8)).use);
  const auto v = lock.admit(heading_from("PTNTHPR", 85.9, 10ms, true));
  EXPECT_TRUE(v.use);
  EXPECT_EQ(v.event, (HeadingSourceEvent{Kind::replaced, Why::more_complete,
                                         SourceId::of("PTNTHPR"), SourceId::of("HCHDG")}));
  EXPECT_FALSE(lock.admit(heading_from("HCHDG", 85.8, 20ms)).use);
  // A second tilt-carrying source does not take over from the first.
  EXPECT_FALSE(lock.admit(heading_from("PXXXHPR", 85.0, 30ms, true)).use);
  EXPECT_TRUE(lock.admit(heading_from("PTNTHPR", 85.9, 40ms, true)).use);
}

TEST(HeadingSourceLock, AnotherSourceTakesOverWhenTheLockedOneFallsSilent) {
  HeadingSourceLock lock;
  EXPECT_TRUE(lock.admit(heading_from("24HDG", 182.1)).use);
  const auto silence = HeadingSourceLock::kSilenceBeforeFailover;
  EXPECT_FALSE(lock.admit(heading_from("04HDM", 186.5, silence - 1ms)).use);
  const auto v = lock.admit(heading_from("04HDM", 186.5, silence));
  EXPECT_TRUE(v.use);
  EXPECT_EQ(v.event, (HeadingSourceEvent{Kind::replaced, Why::locked_source_silent,
                                         SourceId::of("04HDM"), SourceId::of("24HDG")}));
  EXPECT_EQ(describe(*v.event), "heading source: using 04HDM now; nothing from 24HDG for 5 s");
  // The old source, back, is now the other one (reported again: the lock changed).
  const auto back = lock.admit(heading_from("24HDG", 182.1, silence + 10ms));
  EXPECT_FALSE(back.use);
  EXPECT_TRUE(back.event);
}

TEST(HeadingSourceLock, AConfiguredSourceIsTheOnlyOne) {
  HeadingSourceLock lock(setting("04HDM"));
  auto v = lock.admit(heading_from("24HDG", 182.1));
  EXPECT_FALSE(v.use);
  ASSERT_TRUE(v.event);
  EXPECT_EQ(v.event->kind, Kind::ignored);
  EXPECT_EQ(v.event->previous.view(), "04HDM");
  v = lock.admit(heading_from("04HDM", 186.5, 10ms));
  EXPECT_TRUE(v.use);
  EXPECT_EQ(v.event,
            (HeadingSourceEvent{Kind::locked, Why::configured, SourceId::of("04HDM"), {}}));
  // Neither silence nor a more complete source moves a configured lock.
  EXPECT_FALSE(lock.admit(heading_from("24HDG", 182.1, 1h, true)).use);
}

TEST(HeadingSourceLock, AnyUsesEveryHeading) {
  HeadingSourceLock lock(setting("any"));
  EXPECT_TRUE(lock.admit(heading_from("24HDG", 182.1)).use);
  EXPECT_TRUE(lock.admit(heading_from("04HDM", 186.5)).use);
  EXPECT_FALSE(lock.locked());
}

TEST(HeadingSourceLock, FieldTiltOnlyAndUnnamedSamplesAlwaysPass) {
  HeadingSourceLock lock;
  ASSERT_TRUE(lock.admit(heading_from("24HDG", 182.1)).use);
  CompassSample field = heading_from("PTNTCCD", 12.3);  // the gateway computes its own heading
  field.field_sensor_uT = Eigen::Vector3d(25.0, -3.0, 43.3);
  EXPECT_TRUE(lock.admit(field).use);
  CompassSample tilt;  // B&G XDR: heel and trim, no heading
  tilt.source = SourceId::of("IIXDR");
  tilt.pitch_sensor_deg = 2.9;
  tilt.roll_sensor_deg = -1.0;
  EXPECT_TRUE(lock.admit(tilt).use);
  CompassSample unnamed;  // HMR3300 *H, OS5000 $C: no sentence address
  unnamed.heading_sensor_deg = 1.0;
  EXPECT_TRUE(lock.admit(unnamed).use);
}

// Issue 11, item 8: the real multiplexer log published 182.1 and 186.5 in turn.
TEST(RealLinesParsed, TwoHeadingSourcesOnOneLine) {
  const std::vector<std::string> lines = log_lines("n2kd-183-merrimac.nmea");
  ASSERT_EQ(lines.size(), 30u);
  ParserConfig parser;
  parser.protocol = Protocol::nmea;
  HeadingSourceLock lock;
  std::vector<double> used;
  std::vector<HeadingSourceEvent> events;
  int dropped = 0;
  Clock::time_point t{};
  for (const std::string& line : lines) {
    t += 100ms;
    const ParseResult r = parse_line(parser, line, t);
    const auto* s = std::get_if<CompassSample>(&r);
    if (!s) continue;
    const HeadingSourceLock::Verdict v = lock.admit(*s);
    if (v.event) events.push_back(*v.event);
    if (!v.use) {
      ++dropped;
      continue;
    }
    ASSERT_TRUE(s->heading_sensor_deg);
    used.push_back(*s->heading_sensor_deg);
  }
  // 7 $24HDG and 13 $04HDM lines: every heading used is 24HDG's, none jumps to 186.5.
  EXPECT_EQ(used, std::vector<double>(7, 182.1));
  EXPECT_EQ(dropped, 13);
  ASSERT_EQ(events.size(), 2u) << "one log line for the lock, one for the other source";
  EXPECT_EQ(events[0].kind, Kind::locked);
  EXPECT_EQ(events[0].source.view(), "24HDG");
  EXPECT_EQ(events[1].kind, Kind::ignored);
  EXPECT_EQ(events[1].source.view(), "04HDM");
}

}  // namespace
}  // namespace cgw::serial::test
