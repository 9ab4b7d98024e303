// Golden lines per protocol (tests/data/serial/*.golden), the hostile lines that every protocol
// must reject (tests/data/serial/hostile_lines.tsv), and the helpers the parsers share.
#include <cmath>
#include <numbers>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "gateway/serial/line_framer.hpp"
#include "gateway/serial/nmea_checksum.hpp"
#include "gateway/serial/physical_limits.hpp"
#include "gateway/serial/protocol.hpp"
#include "gateway/serial/text_fields.hpp"
#include "tests/serial/golden_file.hpp"

namespace cgw::serial::test {
namespace {

const Clock::time_point kArrival = Clock::time_point(std::chrono::seconds(42));

class GoldenLine : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(GoldenLine, ParsesAsExpected) {
  const GoldenCase& c = GetParam();
  ASSERT_TRUE(c.load_error.empty()) << c.load_error;
  SCOPED_TRACE(c.file + ":" + std::to_string(c.line_no) + " '" + c.line + "'");
  const ParseResult r = parse_line(c.config, c.line, kArrival);
  check_expectation(r, c.expectation);
  if (const auto* s = std::get_if<CompassSample>(&r)) {
    EXPECT_EQ(s->arrival, kArrival);
  }
}

std::string golden_name(const ::testing::TestParamInfo<GoldenCase>& p) {
  return case_name(p.param);
}

INSTANTIATE_TEST_SUITE_P(Hmr3300, GoldenLine, ::testing::ValuesIn(load_golden("hmr3300.golden")),
                         golden_name);
INSTANTIATE_TEST_SUITE_P(Hmr3000, GoldenLine, ::testing::ValuesIn(load_golden("hmr3000.golden")),
                         golden_name);
INSTANTIATE_TEST_SUITE_P(Nmea, GoldenLine, ::testing::ValuesIn(load_golden("nmea.golden")),
                         golden_name);
INSTANTIATE_TEST_SUITE_P(Os5000, GoldenLine, ::testing::ValuesIn(load_golden("os5000.golden")),
                         golden_name);

// ---- hostile lines ------------------------------------------------------------------------

class HostileLine : public ::testing::TestWithParam<HostileCase> {};

TEST_P(HostileLine, RejectedByEveryProtocolWithItsReason) {
  const HostileCase& c = GetParam();
  ASSERT_TRUE(c.load_error.empty()) << c.load_error;
  std::string row = "hostile " + c.name + " (" + std::to_string(c.line.size()) + " bytes):";
  for (const Protocol p :
       {Protocol::hmr3300, Protocol::hmr3000, Protocol::nmea, Protocol::os5000}) {
    ParserConfig config;
    config.protocol = p;
    const ParseResult r = parse_line(config, c.line, kArrival);
    row += " " + std::string(protocol_name(p)) + "=" + describe(r);
    const auto* j = std::get_if<Rejection>(&r);
    ASSERT_NE(j, nullptr) << protocol_name(p) << " accepted hostile line " << c.name << ": "
                          << describe(r);
    EXPECT_EQ(to_string(j->reason), c.reasons[static_cast<std::size_t>(p)])
        << protocol_name(p) << " on " << c.name;
  }
  std::cout << row << '\n';
}

std::string hostile_name(const ::testing::TestParamInfo<HostileCase>& p) {
  return p.param.name;
}

INSTANTIATE_TEST_SUITE_P(Lines, HostileLine, ::testing::ValuesIn(load_hostile()), hostile_name);

// The same lines as a byte stream through the framer, terminated and then all run together
// without any terminator: nothing gets through, and the framer's memory stays fixed.
TEST(HostileStream, NothingGetsThroughTheFramerAndParsers) {
  const std::vector<HostileCase> cases = load_hostile();
  ASSERT_GT(cases.size(), 30u);
  std::string terminated, unterminated;
  for (const HostileCase& c : cases) {
    terminated += c.line + "\r\n";
    unterminated += c.line;
  }
  for (const Protocol p :
       {Protocol::hmr3300, Protocol::hmr3000, Protocol::nmea, Protocol::os5000}) {
    ParserConfig config;
    config.protocol = p;
    for (const std::string* stream : {&terminated, &unterminated}) {
      LineFramer framer;
      int lines = 0, overflows = 0, samples = 0;
      framer.feed(
          std::span<const char>(stream->data(), stream->size()),
          [&](std::string_view line) {
            ++lines;
            if (std::holds_alternative<CompassSample>(parse_line(config, line, kArrival))) {
              ++samples;
              ADD_FAILURE() << protocol_name(p) << " accepted '" << line << "'";
            }
          },
          [&] { ++overflows; });
      EXPECT_EQ(samples, 0);
      EXPECT_LE(framer.pending(), framer.max_line_length());
      if (stream == &terminated) {
        EXPECT_EQ(overflows, 4);  // the three 10 kB lines and the 269-byte XDR
        EXPECT_GT(lines, 30);
      } else {
        EXPECT_EQ(lines, 0);  // no terminator anywhere: no line, only overflows
        EXPECT_GE(overflows, 1);
      }
    }
  }
}

// ---- shared helpers -------------------------------------------------------------------------

TEST(NmeaChecksum, MatchesTheResearchExamples) {
  // Values recomputed independently in docs/research/serial_protocols.md.
  EXPECT_EQ(nmea_frame('$', "PTNT,HPR"), "$PTNT,HPR*78");
  EXPECT_EQ(nmea_frame('$', "TNHCQ,HDG"), "$TNHCQ,HDG*27");
  EXPECT_EQ(nmea_frame('#', "BA4H=32T"), "#BA4H=32T*17");
  EXPECT_EQ(nmea_frame('#', "!0000"), "#!0000*21");
  EXPECT_EQ(nmea_checksum(""), 0);
}

TEST(NmeaChecksum, UnframeReportsEachStatus) {
  EXPECT_EQ(unframe_sentence("$HCHDT,86.2,T*15").status, ChecksumStatus::valid);
  EXPECT_EQ(unframe_sentence("$HCHDT,86.2,T*15").payload, "HCHDT,86.2,T");
  EXPECT_EQ(unframe_sentence("$HCHDT,86.2,T*15  ").status, ChecksumStatus::valid);
  EXPECT_EQ(unframe_sentence("$HCHDT,86.2,T*16").status, ChecksumStatus::mismatch);
  EXPECT_EQ(unframe_sentence("$HCHDT,86.2,T").status, ChecksumStatus::missing);
  EXPECT_EQ(unframe_sentence("$HCHDT,86.2,T*1").status, ChecksumStatus::malformed);
  EXPECT_EQ(unframe_sentence("$HCHDT,86.2,T*1Z").status, ChecksumStatus::malformed);
}

TEST(TextFields, StrictDecimalForm) {
  EXPECT_EQ(parse_decimal("12.5"), 12.5);
  EXPECT_EQ(parse_decimal(" -0.5 "), -0.5);
  EXPECT_EQ(parse_decimal("+3"), 3.0);
  EXPECT_EQ(parse_decimal(".5"), 0.5);
  EXPECT_EQ(parse_decimal("5."), 5.0);
  for (const char* bad :
       {"", "-", ".", "1e5", "1E5", "inf", "nan", "0x10", "1.2.3", "1,5", "--1", "1 2", "+-1"}) {
    EXPECT_FALSE(parse_decimal(bad).has_value()) << bad;
  }
  EXPECT_EQ(parse_integer("-1894"), -1894);
  EXPECT_FALSE(parse_integer("12.0").has_value());
  EXPECT_FALSE(parse_integer("1234567890123456789").has_value());
}

TEST(TextFields, SplitNeverOverflowsItsOutput) {
  std::array<std::string_view, 3> out;
  EXPECT_EQ(split_fields("a,b,c", ',', out), 3u);
  EXPECT_EQ(out[2], "c");
  EXPECT_EQ(split_fields("", ',', out), 1u);
  EXPECT_FALSE(split_fields("a,b,c,d", ',', out).has_value());
}

TEST(ProtocolSelection, ByName) {
  for (const char* name : {"hmr3300", "hmr3000", "os5000", "nmea"}) {
    const auto p = protocol_from_name(name);
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_EQ(protocol_name(*p), name);
  }
  EXPECT_FALSE(protocol_from_name("HMR3300").has_value());
  EXPECT_FALSE(protocol_from_name("nmea0183").has_value());
}

TEST(ProtocolSelection, Hmr3000RepliesOnlyUnderHmr3000) {
  ParserConfig c;
  c.protocol = Protocol::hmr3000;
  EXPECT_TRUE(std::holds_alternative<DeviceMessage>(parse_line(c, "#!0000*21", kArrival)));
  c.protocol = Protocol::nmea;
  EXPECT_EQ(std::get<Rejection>(parse_line(c, "#!0000*21", kArrival)).reason,
            RejectReason::unknown_sentence);
}

// ---- axis and sign conventions, against the device's own values in the same line ----------

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Pitch and roll of a specific force in our sensor frame (docs/conventions.md: x forward,
// y right, z down; at rest the force points up, so down = -f).
struct Tilt {
  double pitch_deg, roll_deg;
};
Tilt tilt_of_specific_force(const Eigen::Vector3d& f) {
  const Eigen::Vector3d d = -f.normalized();
  return {std::atan2(-d.x(), std::hypot(d.y(), d.z())) * kRadToDeg,
          std::atan2(d.y(), d.z()) * kRadToDeg};
}

// Issue 11, item 7: the OS5000 manual's line was published with roll 165.92 although the device
// says -14.0 and its own accelerometer agrees with it.
TEST(RealLinesParsed, Os5000AccelerometerConvention) {
  ParserConfig c;
  c.protocol = Protocol::os5000;
  const ParseResult r = parse_line(
      c, "$C212.4P2.5R-14.0T28.4Mx107977.90My-79422.00Mz173.27Ax0.045Ay-0.245Az0.977*3A", kArrival);
  const auto* s = std::get_if<CompassSample>(&r);
  ASSERT_NE(s, nullptr) << describe(r);
  ASSERT_TRUE(s->accel_sensor_g && s->pitch_sensor_deg && s->roll_sensor_deg);
  const Tilt t = tilt_of_specific_force(*s->accel_sensor_g);
  // The device rounds P and R to 0.1 and Ax..Az to 0.001 g: they agree within 0.1 degrees.
  EXPECT_NEAR(t.pitch_deg, *s->pitch_sensor_deg, 0.1);
  EXPECT_NEAR(t.roll_deg, *s->roll_sensor_deg, 0.1);
  // At rest the magnitude is 1 g (1.008 here).
  EXPECT_NEAR(s->accel_sensor_g->norm(), 1.0, 0.02);
  // Its field read as milligauss is 13 400 uT, which no magnetometer measures: not used.
  EXPECT_FALSE(s->field_sensor_uT);
  EXPECT_TRUE(has(s->status, DeviceStatus::field_implausible));
}

TEST(RealLinesParsed, ImpossibleFieldMagnitudeIsNotUsed) {
  ParserConfig c;
  c.protocol = Protocol::nmea;
  c.nmea.require_checksum = false;
  // XDR MAGX in milligauss: 10000 mG = 1000 uT is the limit itself, still used; 10001 is not.
  const auto at = [&](const char* magx) {
    return parse_line(
        c,
        std::string("$HCXDR,A,1.0,D,PITCH,A,2.0,D,ROLL,G,") + magx + ",,MAGX,G,0,,MAGY,G,0,,MAGZ",
        kArrival);
  };
  const ParseResult limit = at("10000");
  ASSERT_TRUE(std::holds_alternative<CompassSample>(limit));
  ASSERT_TRUE(std::get<CompassSample>(limit).field_sensor_uT);
  EXPECT_DOUBLE_EQ(std::get<CompassSample>(limit).field_sensor_uT->x(), kFieldMagnitudeLimit_uT);
  const ParseResult over = at("10001");
  ASSERT_TRUE(std::holds_alternative<CompassSample>(over));
  EXPECT_FALSE(std::get<CompassSample>(over).field_sensor_uT);
  EXPECT_EQ(std::get<CompassSample>(over).pitch_sensor_deg, 1.0) << "the tilt stays usable";
  EXPECT_TRUE(has(std::get<CompassSample>(over).status, DeviceStatus::field_implausible));
  EXPECT_EQ(to_string(RejectReason::implausible_field), "implausible_field");
  EXPECT_EQ(to_string(RejectReason::other_heading_source), "other_heading_source");
}

}  // namespace
}  // namespace cgw::serial::test
