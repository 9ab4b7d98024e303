// The native profile (gateway/profiles/native_profile.hpp): commands of this node become session
// events (malformed ones too, so each gets its answer), other frames nothing; the periodic
// messages follow the schedule; GatewayHealth carries counts per period.
#include "gateway/profiles/native_profile.hpp"

#include <gtest/gtest.h>

#include "can/messages.hpp"

namespace {

using namespace std::chrono_literals;
using cgw::gateway::Command;
using cgw::gateway::GatewayConfig;
using cgw::gateway::MalformedCommand;
using cgw::gateway::profiles::Clock;
using cgw::gateway::profiles::GatewaySnapshot;
using cgw::gateway::profiles::NativeProfile;
using cgw::gateway::profiles::ProfileOutput;

const Clock::time_point t0{std::chrono::seconds(100)};

cgw::can::ReceivedFrame received(const can_frame& f) {
  cgw::can::ReceivedFrame r;
  r.frame = f;
  return r;
}

TEST(NativeProfile, CommandsOfThisNodeBecomeSessionEvents) {
  GatewayConfig c;
  NativeProfile p(c, t0);
  cgw::can::GatewayCommandMsg m;
  m.opcode = cgw::can::Opcode::request_status;
  m.sequence = 4;
  m.argument = 0;
  ProfileOutput out;
  p.on_frame(received(cgw::can::encode(m, p.ids())), t0, out);
  ASSERT_EQ(out.session_events.size(), 1u);
  EXPECT_EQ(std::get<Command>(out.session_events[0]).sequence, 4);

  can_frame shortf = cgw::can::encode(m, p.ids());
  shortf.len = 3;
  ProfileOutput bad;
  p.on_frame(received(shortf), t0, bad);
  ASSERT_EQ(bad.session_events.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<MalformedCommand>(bad.session_events[0]));

  can_frame other = cgw::can::encode(m, cgw::can::default_scheme(false, 3));  // node 3
  ProfileOutput none;
  p.on_frame(received(other), t0, none);
  EXPECT_TRUE(none.session_events.empty());
}

TEST(NativeProfile, HealthCountsArePerPeriod) {
  GatewayConfig c;
  NativeProfile p(c, t0);
  std::optional<cgw::gateway::CarrierOutputs> latest;
  GatewaySnapshot g;
  g.latest = &latest;
  g.serial_lines_accepted = 10;
  ProfileOutput first;
  p.on_tick(g, t0 + 1s, first);
  g.serial_lines_accepted = 25;
  ProfileOutput second;
  p.on_tick(g, t0 + 2s, second);
  std::vector<std::uint32_t> counts;
  for (const auto& f : second.frames) {
    if (auto h = cgw::can::decode<cgw::can::GatewayHealthMsg>(f.frame, p.ids())) {
      counts.push_back(*h->serial_lines_accepted);
    }
  }
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts[0], 15u);
}

// Issue 11, item 10: RequestStatus with no calibration answered Quality = Rejected. A result
// without a report goes out with every signal not-available, Quality (raw 15) included.
TEST(NativeProfile, NotAvailableIsNotOkInTheResultWithoutACalibration) {
  GatewayConfig c;
  NativeProfile p(c, t0);
  ProfileOutput out;
  p.on_result(cgw::gateway::PublishResult{}, out);
  ASSERT_EQ(out.frames.size(), 1u);
  EXPECT_EQ((out.frames[0].frame.data[7] >> 2) & 0x0F, 0x0F) << "Quality raw 15";
  const auto d = cgw::can::decode<cgw::can::CalibrationResultMsg>(out.frames[0].frame, p.ids());
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->quality);
  EXPECT_FALSE(d->alpha_deg);
  EXPECT_FALSE(d->active);
}

// Issue 11, item 10: the first CompassHeading after start said SensorState Ok with every value
// not-available, and Magnetic whatever the configuration said.
TEST(NativeProfile, NotAvailableIsNotOkInTheFirstHeading) {
  GatewayConfig c;
  c.output.heading_reference = cgw::can::HeadingReference::true_north;
  NativeProfile p(c, t0);
  std::optional<cgw::gateway::CarrierOutputs> latest;
  GatewaySnapshot g;
  g.latest = &latest;
  g.sensor_state = cgw::can::SensorState::ok;  // even if the wiring said Ok
  ProfileOutput out;
  p.on_tick(g, t0 + 1s, out);
  std::optional<cgw::can::CompassHeadingMsg> h;
  for (const auto& f : out.frames) {
    if (auto d = cgw::can::decode<cgw::can::CompassHeadingMsg>(f.frame, p.ids())) h = d;
  }
  ASSERT_TRUE(h);
  EXPECT_EQ(h->sensor_state, cgw::can::SensorState::no_data);
  EXPECT_EQ(h->reference, cgw::can::HeadingReference::true_north);
  EXPECT_FALSE(h->heading_deg);
}

}  // namespace
