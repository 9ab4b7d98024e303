// Real lines from public logs (tests/data/serial/logs/, each naming its source) through the
// pipeline as the gateway wires it: parser, heading-source lock (the reader's), sample processor,
// the native CompassHeading message, and that message encoded and decoded as it goes on the bus.
// Issue 11, "What real devices and networks send", items 6 to 10.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "can/messages.hpp"
#include "gateway/pipeline/output_messages.hpp"
#include "gateway/pipeline/sample_processor.hpp"
#include "gateway/serial/heading_source.hpp"
#include "gateway/serial/protocol.hpp"
#include "tests/serial/log_lines.hpp"

namespace cgw::gateway {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace real_lines_test {
namespace {

using namespace std::chrono_literals;
using can::HeadingReference;
using can::SensorState;
using serial::test::log_lines;

// One CompassHeading as a CAN client decodes it from the bus.
can::CompassHeadingMsg on_the_bus(const can::CompassHeadingMsg& m) {
  const can::IdScheme ids = can::default_scheme(false);
  const auto decoded = can::decode<can::CompassHeadingMsg>(can::encode(m, ids), ids);
  EXPECT_TRUE(decoded);
  return decoded.value_or(can::CompassHeadingMsg{});
}

// The pipeline of gateway_app.cpp without its I/O: every line of a log, one every 40 ms, and
// the CompassHeading the next TX tick sends after each accepted sample.
class Pipeline {
 public:
  explicit Pipeline(HeadingSettings settings, serial::Protocol protocol = serial::Protocol::nmea,
                    double field_uT_per_unit = 0.1)
      : processor_(settings), messages_(settings.reference) {
    parser_.protocol = protocol;
    parser_.os5000.field_uT_per_unit = field_uT_per_unit;
  }

  // The published message after `line`, or nullopt when the line was not used.
  std::optional<can::CompassHeadingMsg> feed(const std::string& line) {
    now_ += 40ms;
    const serial::ParseResult r = serial::parse_line(parser_, line, now_);
    const auto* s = std::get_if<serial::CompassSample>(&r);
    if (!s || !lock_.admit(*s).use) return std::nullopt;
    const CarrierOutputs out = processor_.process(*s);
    state_.on_sample(out.device_alarm);
    messages_.update(out);
    return on_the_bus(messages_.heading(state_.state()));
  }
  std::vector<can::CompassHeadingMsg> feed_log(const std::string& name) {
    std::vector<can::CompassHeadingMsg> sent;
    for (const std::string& line : log_lines(name)) {
      if (auto m = feed(line)) sent.push_back(*m);
    }
    return sent;
  }
  // A TX tick without a new sample.
  can::CompassHeadingMsg tick() { return on_the_bus(messages_.heading(state_.state())); }
  void link(serial::LinkState s) { state_.on_link(s); }

 private:
  serial::ParserConfig parser_;
  serial::HeadingSourceLock lock_;
  SampleProcessor processor_;
  OutputMessages messages_;
  SensorStateTracker state_;
  serial::Clock::time_point now_{};
};

std::vector<double> headings(const std::vector<can::CompassHeadingMsg>& sent) {
  std::vector<double> out;
  for (const auto& m : sent) {
    if (m.heading_deg) out.push_back(*m.heading_deg);
  }
  return out;
}

// ---- item 6 --------------------------------------------------------------------------------

// $HEHDT / $GPHDT were published as Magnetic under the default configuration.
TEST(RealLinesPublished, TrueHeadingIsNotLabelledMagnetic) {
  for (const char* log : {"saab-r4.nmea", "rst39.nmea"}) {
    SCOPED_TRACE(log);
    // Default configuration: magnetic asked for, no declination known. A true heading stays
    // true: it cannot be made magnetic without the declination.
    Pipeline p({HeadingReference::magnetic, std::nullopt});
    p.link(serial::LinkState::connected);
    const auto sent = p.feed_log(log);
    ASSERT_EQ(sent.size(), 3u);
    for (const auto& m : sent) {
      EXPECT_EQ(m.reference, HeadingReference::true_north);
      EXPECT_EQ(m.sensor_state, SensorState::ok);
      ASSERT_TRUE(m.heading_deg);
    }
  }
  Pipeline saab({HeadingReference::magnetic, std::nullopt});
  saab.link(serial::LinkState::connected);
  const std::vector<double> expect{4.0, 4.0, 4.1};
  const auto got = headings(saab.feed_log("saab-r4.nmea"));
  ASSERT_EQ(got.size(), expect.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_NEAR(got[i], expect[i], 0.01);

  // Magnetic asked for with a known declination (east 2.5): converted, and labelled so.
  Pipeline magnetic({HeadingReference::magnetic, 2.5});
  magnetic.link(serial::LinkState::connected);
  const auto m = magnetic.feed_log("rst39.nmea");
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].reference, HeadingReference::magnetic);
  EXPECT_NEAR(*m[0].heading_deg, 25.50 - 2.5, 0.01);

  // True asked for: a true heading is used as it is, with or without a declination.
  for (const std::optional<double> d : {std::optional<double>{}, std::optional<double>{2.5}}) {
    Pipeline t({HeadingReference::true_north, d});
    t.link(serial::LinkState::connected);
    const auto sent = t.feed_log("rst39.nmea");
    ASSERT_EQ(sent.size(), 3u);
    EXPECT_EQ(sent[1].reference, HeadingReference::true_north);
    EXPECT_NEAR(*sent[1].heading_deg, 43.31, 0.01);
  }

  // A magnetic source likewise: true only with a declination, else it stays magnetic.
  Pipeline no_declination({HeadingReference::true_north, std::nullopt});
  no_declination.link(serial::LinkState::connected);
  const auto hdm = no_declination.feed("$04HDM,186.5,M*2C");
  ASSERT_TRUE(hdm && hdm->heading_deg);
  EXPECT_EQ(hdm->reference, HeadingReference::magnetic);
  EXPECT_NEAR(*hdm->heading_deg, 186.5, 0.01);
  Pipeline with_declination({HeadingReference::true_north, 2.5});
  with_declination.link(serial::LinkState::connected);
  const auto hdm_true = with_declination.feed("$04HDM,186.5,M*2C");
  ASSERT_TRUE(hdm_true && hdm_true->heading_deg);
  EXPECT_EQ(hdm_true->reference, HeadingReference::true_north);
  EXPECT_NEAR(*hdm_true->heading_deg, 189.0, 0.01);
}

// ---- item 7 --------------------------------------------------------------------------------

constexpr const char* kOs5000ManualLine =
    "$C212.4P2.5R-14.0T28.4Mx107977.90My-79422.00Mz173.27Ax0.045Ay-0.245Az0.977*3A";

// The manual's line was published with roll 165.92 (the accelerometer read as z up).
TEST(RealLinesPublished, Os5000AccelerometerConvention) {
  // Default scale: its field (13 400 uT) is impossible and dropped; the device's own attitude
  // is published.
  Pipeline as_is({}, serial::Protocol::os5000);
  as_is.link(serial::LinkState::connected);
  const auto a = as_is.feed(kOs5000ManualLine);
  ASSERT_TRUE(a && a->roll_deg && a->pitch_deg && a->heading_deg);
  EXPECT_NEAR(*a->roll_deg, -14.0, 0.01);
  EXPECT_NEAR(*a->pitch_deg, 2.5, 0.01);
  EXPECT_NEAR(*a->heading_deg, 212.4, 0.01);
  EXPECT_FALSE(a->level_assumed);

  // A scale that makes the field Earth-like (about 67 uT): the field path, tilt from the
  // accelerometer, which agrees with the device's own roll and pitch.
  Pipeline scaled({}, serial::Protocol::os5000, 0.0005);
  scaled.link(serial::LinkState::connected);
  const auto b = scaled.feed(kOs5000ManualLine);
  ASSERT_TRUE(b && b->roll_deg && b->pitch_deg);
  EXPECT_NEAR(*b->roll_deg, -14.0, 0.1);
  EXPECT_NEAR(*b->pitch_deg, 2.5, 0.1);
  EXPECT_FALSE(b->level_assumed);
}

// ---- item 8 --------------------------------------------------------------------------------

// The multiplexer's log made the published heading jump 182.1 <-> 186.5 every line.
TEST(RealLinesPublished, TwoHeadingSourcesOnOneLine) {
  Pipeline p({});
  p.link(serial::LinkState::connected);
  const std::vector<double> got = headings(p.feed_log("n2kd-183-merrimac.nmea"));
  ASSERT_EQ(got.size(), 7u);
  for (double h : got)
    EXPECT_NEAR(h, 182.1, 0.01);
}

// ---- item 9 --------------------------------------------------------------------------------

// B&G's $IIXDR with HEEL and TRIM was rejected as no_value.
TEST(RealLinesPublished, BAndGStyleXdr) {
  Pipeline p({});
  p.link(serial::LinkState::connected);
  const auto lines = log_lines("bundg_zeus_9.nmea");
  std::vector<can::CompassHeadingMsg> tilt;
  for (const std::string& line : lines) {
    const auto m = p.feed(line);
    if (line.rfind("$IIXDR", 0) == 0) {
      ASSERT_TRUE(m) << line;
      tilt.push_back(*m);
    }
  }
  ASSERT_EQ(tilt.size(), 2u);
  ASSERT_TRUE(tilt[0].pitch_deg && tilt[0].roll_deg);
  EXPECT_NEAR(*tilt[0].roll_deg, -1.0, 0.01);  // HEEL
  EXPECT_NEAR(*tilt[0].pitch_deg, 2.9, 0.01);  // TRIM
  EXPECT_NEAR(*tilt[1].roll_deg, -3.0, 0.01);
  EXPECT_NEAR(*tilt[1].pitch_deg, 3.7, 0.01);
  EXPECT_EQ(tilt[0].sensor_state, SensorState::ok);
}

// ---- item 10 -------------------------------------------------------------------------------

// The first CompassHeading had every value not-available but SensorState Ok, and the
// configured reference wrong.
TEST(RealLinesPublished, NotAvailableIsNotOk) {
  Pipeline p({HeadingReference::true_north, std::nullopt});
  // Before the port opens.
  EXPECT_EQ(p.tick().sensor_state, SensorState::disconnected);
  // The port is open (the link says connected), nothing has arrived yet.
  p.link(serial::LinkState::connected);
  const auto first = p.tick();
  EXPECT_EQ(first.sensor_state, SensorState::no_data);
  EXPECT_FALSE(first.heading_deg);
  EXPECT_EQ(first.reference, HeadingReference::true_north) << "what the configuration asks";
  // The first real line: Ok, with the source's reference.
  const auto hehdt = p.feed("$HEHDT,4.0,T*2B");
  ASSERT_TRUE(hehdt && hehdt->heading_deg);
  EXPECT_EQ(hehdt->sensor_state, SensorState::ok);
  EXPECT_EQ(hehdt->reference, HeadingReference::true_north);
  // Between samples of a slow source the sensor is still Ok (values not repeated).
  const auto between = p.tick();
  EXPECT_EQ(between.sensor_state, SensorState::ok);
  EXPECT_FALSE(between.heading_deg);
  // Unplugged and back: NoData again until the next sample.
  p.link(serial::LinkState::disconnected);
  EXPECT_EQ(p.tick().sensor_state, SensorState::disconnected);
  p.link(serial::LinkState::connected);
  EXPECT_EQ(p.tick().sensor_state, SensorState::no_data);
  const auto again = p.feed("$HEHDT,4.1,T*2A");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->sensor_state, SensorState::ok);

  // Magnetic configured, a true source: magnetic until the source says otherwise.
  Pipeline m({HeadingReference::magnetic, std::nullopt});
  m.link(serial::LinkState::connected);
  EXPECT_EQ(m.tick().reference, HeadingReference::magnetic);
  EXPECT_EQ(m.feed("$GPHDT,25.50,T*37")->reference, HeadingReference::true_north);
}

// The message-level guard holds even when the wiring reports Ok for an open port before any
// sample (gateway_app.cpp derives the state from the link alone).
TEST(RealLinesPublished, NotAvailableIsNotOkWhateverTheLinkSays) {
  OutputMessages m(HeadingReference::true_north);
  const auto first = m.heading(SensorState::ok);
  EXPECT_EQ(first.sensor_state, SensorState::no_data);
  EXPECT_EQ(first.reference, HeadingReference::true_north);
  CarrierOutputs o;
  o.sample_time = serial::Clock::time_point{} + 1s;
  o.heading_deg = 4.0;
  o.reference = HeadingReference::true_north;
  m.update(o);
  EXPECT_EQ(m.heading(SensorState::ok).sensor_state, SensorState::ok);
  EXPECT_EQ(m.heading(SensorState::ok).sensor_state, SensorState::ok);
  EXPECT_EQ(m.heading(SensorState::disconnected).sensor_state, SensorState::disconnected);
  EXPECT_EQ(m.heading(SensorState::ok).sensor_state, SensorState::no_data)
      << "reconnected, no sample since";
  o.sample_time += 1s;
  m.update(o);
  EXPECT_EQ(m.heading(SensorState::device_alarm).sensor_state, SensorState::device_alarm);
}

}  // namespace
}  // namespace real_lines_test

}  // namespace cgw::gateway
