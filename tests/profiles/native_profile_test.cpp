// The native profile (gateway/profiles/native_profile.hpp): commands of this node become session
// events (malformed ones too, so each gets its answer), other frames nothing; with 29-bit IDs a
// command comes from any source address and its ack goes back there; the periodic messages
// follow the schedule; GatewayHealth carries counts per period, GatewayCounters and GatewayDrops
// cumulative ones.
#include "gateway/profiles/native_profile.hpp"

#include <gtest/gtest.h>

#include "can/messages.hpp"

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace native_profile_test {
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

namespace on_sample {

std::vector<cgw::can::CompassHeadingMsg> headings(const ProfileOutput& out,
                                                  const cgw::can::IdScheme& ids) {
  std::vector<cgw::can::CompassHeadingMsg> v;
  for (const auto& f : out.frames)
    if (auto d = cgw::can::decode<cgw::can::CompassHeadingMsg>(f.frame, ids)) v.push_back(*d);
  return v;
}

cgw::gateway::CarrierOutputs sample_at(Clock::time_point t, double heading_deg) {
  cgw::gateway::CarrierOutputs o;
  o.sample_time = t;
  o.heading_deg = heading_deg;
  return o;
}

// Issue 12: with the fixed schedule a sample waited 0 to one period for its tick (p50 55 ms at
// 10 Hz input). On sample (the native default) it goes out with the call that brought it.
TEST(NativeProfile, SendOnSampleSendsTheSamplesFramesAtOnce) {
  GatewayConfig c;
  NativeProfile p(c, t0);
  std::optional<cgw::gateway::CarrierOutputs> latest = sample_at(t0 + 37ms, 123.4);
  ProfileOutput out;
  p.on_sample(*latest, t0 + 37ms, out);
  const auto h = headings(out, p.ids());
  ASSERT_EQ(h.size(), 1u);
  ASSERT_TRUE(h[0].heading_deg);
  EXPECT_NEAR(*h[0].heading_deg, 123.4, 0.01);
  EXPECT_EQ(h[0].sensor_state, cgw::can::SensorState::ok);
  // Nothing more for this sample at the next wakeups before the liveness period.
  GatewaySnapshot g;
  g.latest = &latest;
  g.sensor_state = cgw::can::SensorState::ok;
  ProfileOutput tick;
  p.on_tick(g, t0 + 100ms, tick);
  EXPECT_TRUE(headings(tick, p.ids()).empty()) << "no repeat, no tick of its own";
  // No sample for 1.5 nominal periods: a not-available frame says the gateway is alive.
  EXPECT_LE(p.next_wakeup(), t0 + 37ms + 150ms);
  ProfileOutput live;
  p.on_tick(g, t0 + 37ms + 150ms, live);
  const auto na = headings(live, p.ids());
  ASSERT_EQ(na.size(), 1u);
  EXPECT_FALSE(na[0].heading_deg);
}

// Issue 12's harness at 100 Hz: two lines that came in one read share its one clock reading, and
// the second went out as not-available (freshness was told by the sample time alone). The
// reader's sample number tells them apart.
TEST(NativeProfile, TwoLinesOfOneReadEachGoOutWithTheirHeading) {
  GatewayConfig c;
  c.rates.compass_heading_hz = 100;
  NativeProfile p(c, t0);
  auto first = sample_at(t0 + 37ms, 10.0);
  first.sample_number = 41;
  auto second = sample_at(t0 + 37ms, 10.5);
  second.sample_number = 42;
  ProfileOutput out;
  p.on_sample(first, t0 + 37ms, out);
  p.on_sample(second, t0 + 37ms, out);
  const auto h = headings(out, p.ids());
  ASSERT_EQ(h.size(), 2u);
  ASSERT_TRUE(h[0].heading_deg && h[1].heading_deg);
  EXPECT_NEAR(*h[0].heading_deg, 10.0, 0.01);
  EXPECT_NEAR(*h[1].heading_deg, 10.5, 0.01);
}

TEST(NativeProfile, ScheduleModeWaitsForTheTick) {
  GatewayConfig c;
  c.rates.tx_mode = cgw::gateway::TxMode::schedule;
  NativeProfile p(c, t0);
  std::optional<cgw::gateway::CarrierOutputs> latest = sample_at(t0 + 37ms, 10.0);
  ProfileOutput out;
  p.on_sample(*latest, t0 + 37ms, out);
  EXPECT_TRUE(headings(out, p.ids()).empty());
  GatewaySnapshot g;
  g.latest = &latest;
  g.sensor_state = cgw::can::SensorState::ok;
  ProfileOutput tick;
  p.on_tick(g, t0 + 100ms, tick);
  const auto h = headings(tick, p.ids());
  ASSERT_EQ(h.size(), 1u);
  EXPECT_TRUE(h[0].heading_deg);
}

}  // namespace on_sample

GatewayConfig extended_config(std::uint8_t node) {
  GatewayConfig c;
  c.can.extended_ids = true;
  c.can.node_id = node;
  return c;
}

cgw::gateway::SendAck ack_of(const Command& c) {
  return {static_cast<std::uint8_t>(c.opcode), c.sequence, cgw::can::CommandResult::ok};
}

// Issue 11, item 11: with 29-bit IDs a command frame carried the gateway's own address as its
// source, so a J1939 tool (which sends from its own address) could not reach it, and the ack went
// to no one in particular. Now: from any source address to our node, the ack back to the sender.
TEST(NativeProfile, TwentyNineBitCommandSourceIsTheSenderAndTheAckGoesBack) {
  NativeProfile p(extended_config(0x23), t0);
  for (const std::uint8_t sender : {std::uint8_t{0xF9}, std::uint8_t{0x22}}) {
    SCOPED_TRACE(int{sender});
    cgw::can::GatewayCommandMsg m{cgw::can::Opcode::request_status, sender, 0};
    const can_frame f = cgw::can::encode(m, p.ids(), sender);
    EXPECT_EQ(f.can_id, (0x18EF2300u | sender) | CAN_EFF_FLAG);  // 18EFnnss
    ProfileOutput out;
    p.on_frame(received(f), t0, out);
    ASSERT_EQ(out.session_events.size(), 1u);
    const Command c = std::get<Command>(out.session_events[0]);
    EXPECT_EQ(c.sequence, sender);

    ProfileOutput ack;
    p.on_ack(ack_of(c), ack);
    ASSERT_EQ(ack.frames.size(), 1u);
    const can_frame& a = ack.frames[0].frame;
    EXPECT_EQ(a.can_id, (0x18EF0023u | (std::uint32_t{sender} << 8)) | CAN_EFF_FLAG);  // 18EFssnn
    EXPECT_EQ(ack.frames[0].cls, cgw::can::TxClass::must_deliver);
    const auto decoded = cgw::can::decode<cgw::can::GatewayCommandAckMsg>(a, p.ids());
    ASSERT_TRUE(decoded);
    EXPECT_EQ(decoded->sequence, sender);
  }

  // A malformed command (wrong length) from 0x22 is answered to 0x22 as well.
  can_frame shortf = cgw::can::encode(cgw::can::GatewayCommandMsg{}, p.ids(), 0x22);
  shortf.len = 3;
  ProfileOutput bad;
  p.on_frame(received(shortf), t0, bad);
  ASSERT_EQ(bad.session_events.size(), 1u);
  ASSERT_TRUE(std::holds_alternative<MalformedCommand>(bad.session_events[0]));
  ProfileOutput bad_ack;
  p.on_ack({std::nullopt, std::nullopt, cgw::can::CommandResult::malformed}, bad_ack);
  ASSERT_EQ(bad_ack.frames.size(), 1u);
  EXPECT_EQ(bad_ack.frames[0].frame.can_id, 0x18EF2223u | CAN_EFF_FLAG);

  // To another node, an ack of someone else, the old Proprietary B command ID: nothing.
  ProfileOutput none;
  p.on_frame(
      received(cgw::can::encode(cgw::can::GatewayCommandMsg{cgw::can::Opcode::request_status, 1, 0},
                                cgw::can::default_scheme(true, 0x24), 0xF9)),
      t0, none);
  can_frame old{};
  old.can_id = 0x18FF4323u | CAN_EFF_FLAG;
  old.len = 8;
  p.on_frame(received(old), t0, none);
  p.on_frame(received(cgw::can::encode(cgw::can::GatewayCommandAckMsg{}, p.ids(), 0xF9)), t0, none);
  EXPECT_TRUE(none.session_events.empty());
}

// The key of the per-source command budget: who sent a frame on_frame would answer.
TEST(NativeProfile, AnswerSourceIsTheSenderOfEveryFrameOnOurCommandId) {
  using cgw::gateway::profiles::kUnaddressedSource;
  const cgw::can::GatewayCommandMsg m{cgw::can::Opcode::request_status, 1, 0};

  NativeProfile std_p(GatewayConfig{}, t0);
  EXPECT_EQ(std_p.answer_source(received(cgw::can::encode(m, std_p.ids()))), kUnaddressedSource);
  can_frame rtr{};
  rtr.can_id = cgw::can::can_id(cgw::can::MessageKind::gateway_command, std_p.ids()) | CAN_RTR_FLAG;
  EXPECT_EQ(std_p.answer_source(received(rtr)), kUnaddressedSource);  // answered Malformed
  can_frame shortf = cgw::can::encode(m, std_p.ids());
  shortf.len = 1;
  EXPECT_EQ(std_p.answer_source(received(shortf)), kUnaddressedSource);
  EXPECT_FALSE(
      std_p.answer_source(received(cgw::can::encode(m, cgw::can::default_scheme(false, 3)))));
  EXPECT_FALSE(
      std_p.answer_source(received(cgw::can::encode(cgw::can::GatewayHealthMsg{}, std_p.ids()))));
  can_frame err = cgw::can::encode(m, std_p.ids());
  err.can_id |= CAN_ERR_FLAG;
  EXPECT_FALSE(std_p.answer_source(received(err)));

  NativeProfile ext_p(extended_config(0x23), t0);
  EXPECT_EQ(ext_p.answer_source(received(cgw::can::encode(m, ext_p.ids(), 0xF9))), 0xF9);
  EXPECT_EQ(ext_p.answer_source(received(cgw::can::encode(m, ext_p.ids(), 0x22))), 0x22);
  can_frame ext_rtr{};
  ext_rtr.can_id = cgw::can::command_id(ext_p.ids(), 0x22) | CAN_RTR_FLAG;
  EXPECT_EQ(ext_p.answer_source(received(ext_rtr)), 0x22);
  EXPECT_FALSE(ext_p.answer_source(
      received(cgw::can::encode(m, cgw::can::default_scheme(true, 0x24), 0xF9))));
  EXPECT_FALSE(ext_p.answer_source(
      received(cgw::can::encode(cgw::can::GatewayCommandAckMsg{}, ext_p.ids(), 0xF9))));
  EXPECT_FALSE(ext_p.answer_source(received(cgw::can::encode(m, std_p.ids()))));  // 11-bit
}

// Issue 12 "Counters that count": GatewayCounters and GatewayDrops every second, cumulative since
// start-up and wrapping (modulo 2^32 and 2^16), straight from the snapshot.
TEST(NativeProfile, CountersThatCountAreCumulativeEverySecond) {
  GatewayConfig c;
  c.rates.gateway_health_hz = 0.2;  // GatewayHealth's rate does not move them
  NativeProfile p(c, t0);
  std::optional<cgw::gateway::CarrierOutputs> latest;
  GatewaySnapshot g;
  g.latest = &latest;
  std::vector<cgw::can::GatewayCountersMsg> counters;
  std::vector<cgw::can::GatewayDropsMsg> drops;
  const auto tick = [&](Clock::time_point now) {
    ProfileOutput out;
    p.on_tick(g, now, out);
    for (const auto& f : out.frames) {
      if (auto m = cgw::can::decode<cgw::can::GatewayCountersMsg>(f.frame, p.ids())) {
        counters.push_back(*m);
      }
      if (auto m = cgw::can::decode<cgw::can::GatewayDropsMsg>(f.frame, p.ids())) {
        drops.push_back(*m);
        EXPECT_EQ(f.cls, cgw::can::TxClass::periodic);
      }
    }
  };
  constexpr std::uint64_t k2e32 = std::uint64_t{1} << 32;
  g.serial_lines_accepted = k2e32 - 10000;  // about to wrap
  g.serial_lines_rejected = 3;
  g.can_rx_dropped_kernel = 5;
  g.commands_dropped_budget = 6;
  g.can_frames_dropped = 65530;
  g.commands_rejected = 8;
  tick(t0 + 500ms);  // not due yet
  EXPECT_TRUE(counters.empty());
  tick(t0 + 1s);
  g.serial_lines_accepted = k2e32 + 10000;  // 20,000 lines in one second, past the wrap
  g.can_frames_dropped = 65536 + 9;         // 15 more, past the wrap
  tick(t0 + 2s);
  ASSERT_EQ(counters.size(), 2u);
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(counters[0].serial_lines_accepted, k2e32 - 10000);
  EXPECT_EQ(counters[0].serial_lines_rejected, 3u);
  EXPECT_EQ(drops[0], (cgw::can::GatewayDropsMsg{5, 6, 65530, 8}));
  EXPECT_EQ(counters[1].serial_lines_accepted, 10000u);
  EXPECT_EQ(drops[1].can_frames_dropped, 9u);
  // A receiver's difference modulo 2^32 / 2^16 is the true count between the frames (GatewayHealth
  // would have said 254).
  EXPECT_EQ(static_cast<std::uint32_t>(counters[1].serial_lines_accepted -
                                       counters[0].serial_lines_accepted),
            20000u);
  EXPECT_EQ(static_cast<std::uint16_t>(drops[1].can_frames_dropped - drops[0].can_frames_dropped),
            15u);
}

}  // namespace

// ---- CompassIntegrity (issue 15) ----------------------------------------------------------------

struct IntegrityFrames {
  std::vector<cgw::can::CompassIntegrityMountMsg> mount;
  std::vector<cgw::can::CompassIntegrityTiltMsg> tilt;
  std::vector<cgw::can::CompassIntegrityDisturbanceMsg> disturbance;
};

IntegrityFrames integrity_frames(const ProfileOutput& out, const cgw::can::IdScheme& ids) {
  IntegrityFrames v;
  for (const auto& f : out.frames) {
    const bool paged = f.cls == cgw::can::TxClass::periodic_paged;
    if (auto m = cgw::can::decode<cgw::can::CompassIntegrityMountMsg>(f.frame, ids)) {
      EXPECT_TRUE(paged);
      v.mount.push_back(*m);
    }
    if (auto m = cgw::can::decode<cgw::can::CompassIntegrityTiltMsg>(f.frame, ids)) {
      EXPECT_TRUE(paged);
      v.tilt.push_back(*m);
    }
    if (auto m = cgw::can::decode<cgw::can::CompassIntegrityDisturbanceMsg>(f.frame, ids)) {
      EXPECT_TRUE(paged);
      v.disturbance.push_back(*m);
    }
  }
  return v;
}

cgw::gateway::IntegrityReport shifted_report() {
  cgw::gateway::IntegrityReport r;
  r.reference_known = true;
  r.samples = 5000;
  r.mount.state = cgw::calib::MountState::shift_suspected;
  r.mount.magnetic =
      cgw::calib::MountEstimate{.misalignment = {.alpha_rad = 2.61 / 57.29577951308232,
                                                 .beta_rad = -0.68 / 57.29577951308232},
                                .sigma_alpha_rad = 0.14 / 57.29577951308232,
                                .sigma_beta_rad = 0.12 / 57.29577951308232,
                                .blocks = 9};
  r.mount.window_turning_deg = 3270.4;
  r.disturbance.heading_sigma_deg = 0.95;
  r.disturbance.disturbances = 2;
  return r;
}

TEST(NativeProfile, CompassIntegrityEverySecondAllPagesInDegrees) {
  GatewayConfig c;
  NativeProfile p(c, t0);
  std::optional<cgw::gateway::CarrierOutputs> latest;
  const cgw::gateway::IntegrityReport r = shifted_report();
  GatewaySnapshot g;
  g.latest = &latest;
  g.integrity = &r;
  ProfileOutput early;
  p.on_tick(g, t0 + 500ms, early);
  EXPECT_TRUE(integrity_frames(early, p.ids()).mount.empty()) << "not due before 1 s";
  ProfileOutput out;
  p.on_tick(g, t0 + 1s, out);
  const IntegrityFrames f = integrity_frames(out, p.ids());
  ASSERT_EQ(f.mount.size(), 1u);
  ASSERT_EQ(f.tilt.size(), 1u);
  ASSERT_EQ(f.disturbance.size(), 1u);
  EXPECT_EQ(f.mount[0].state, cgw::can::MountState::shift_suspected);
  EXPECT_NEAR(*f.mount[0].alpha_deg, 2.61, 0.006);
  EXPECT_NEAR(*f.mount[0].beta_deg, -0.68, 0.006);
  EXPECT_NEAR(*f.mount[0].sigma_alpha_deg, 0.14, 0.006);
  EXPECT_NEAR(*f.mount[0].window_turning_deg, 3270.0, 0.6);
  EXPECT_FALSE(f.tilt[0].alpha_deg) << "no tilt estimate: not available";
  EXPECT_FALSE(f.disturbance[0].disturbed);
  EXPECT_NEAR(*f.disturbance[0].heading_sigma_deg, 0.95, 0.03);
  EXPECT_EQ(f.disturbance[0].disturbances, 2u);
}

TEST(NativeProfile, CompassIntegrityWithoutAReferenceSaysNoReference) {
  GatewayConfig c;
  NativeProfile p(c, t0);
  std::optional<cgw::gateway::CarrierOutputs> latest;
  const cgw::gateway::IntegrityReport r;  // no calibration with a swing
  GatewaySnapshot g;
  g.latest = &latest;
  g.integrity = &r;
  ProfileOutput out;
  p.on_tick(g, t0 + 1s, out);
  const IntegrityFrames f = integrity_frames(out, p.ids());
  ASSERT_EQ(f.mount.size(), 1u);
  EXPECT_EQ(f.mount[0].state, cgw::can::MountState::no_reference);
  EXPECT_FALSE(f.mount[0].alpha_deg);
  EXPECT_FALSE(f.mount[0].window_turning_deg);
  ASSERT_EQ(f.disturbance.size(), 1u);
  EXPECT_FALSE(f.disturbance[0].heading_sigma_deg);
}

// A change of state goes out at once (only the pages it concerns); while disturbed the
// Disturbance page follows every 200 ms, and stops when the flag clears.
TEST(NativeProfile, IntegrityChangesGoOutAtOnceAndADisturbanceAtTheFastCycle) {
  GatewayConfig c;
  NativeProfile p(c, t0);
  std::optional<cgw::gateway::CarrierOutputs> latest;
  cgw::gateway::IntegrityReport r = shifted_report();
  r.disturbance.disturbed = true;
  r.disturbance.magnitude_deviation = 4.9;
  r.disturbance.inclination_deviation_deg = -2.1;
  r.disturbance.heading_sigma_deg = 14.2;
  r.disturbance.disturbances = 3;
  ProfileOutput now;
  p.on_integrity(r, cgw::gateway::IntegrityChanges{.disturbance = true}, t0 + 120ms, now);
  IntegrityFrames f = integrity_frames(now, p.ids());
  EXPECT_TRUE(f.mount.empty());
  EXPECT_TRUE(f.tilt.empty());
  ASSERT_EQ(f.disturbance.size(), 1u);
  EXPECT_TRUE(f.disturbance[0].disturbed);
  EXPECT_NEAR(*f.disturbance[0].magnitude_deviation_uT, 4.9, 0.03);
  EXPECT_NEAR(*f.disturbance[0].inclination_deviation_deg, -2.1, 0.03);
  EXPECT_NEAR(*f.disturbance[0].heading_sigma_deg, 14.2, 0.03);

  EXPECT_LE(p.next_wakeup(), t0 + 320ms) << "the fast cycle wakes the profile";
  GatewaySnapshot g;
  g.latest = &latest;
  g.integrity = &r;
  ProfileOutput fast;
  p.on_tick(g, t0 + 320ms, fast);
  f = integrity_frames(fast, p.ids());
  EXPECT_TRUE(f.mount.empty());
  EXPECT_EQ(f.disturbance.size(), 1u);

  r.disturbance.disturbed = false;
  ProfileOutput cleared;
  p.on_integrity(r, cgw::gateway::IntegrityChanges{.disturbance = true}, t0 + 400ms, cleared);
  f = integrity_frames(cleared, p.ids());
  ASSERT_EQ(f.disturbance.size(), 1u);
  EXPECT_FALSE(f.disturbance[0].disturbed);
  ProfileOutput later;
  p.on_tick(g, t0 + 600ms, later);
  EXPECT_TRUE(integrity_frames(later, p.ids()).disturbance.empty()) << "no fast cycle when clear";

  ProfileOutput shift;
  p.on_integrity(r, cgw::gateway::IntegrityChanges{.mount_state = true}, t0 + 700ms, shift);
  f = integrity_frames(shift, p.ids());
  ASSERT_EQ(f.mount.size(), 1u);
  EXPECT_TRUE(f.disturbance.empty());
}

// A disturbed sample's heading is sent, marked FieldDisturbed (degraded, not missing), and
// GatewayHealth says the same.
TEST(NativeProfile, ADisturbedSampleSendsItsHeadingAsFieldDisturbed) {
  GatewayConfig c;
  NativeProfile p(c, t0);
  cgw::gateway::CarrierOutputs o = on_sample::sample_at(t0 + 37ms, 211.5);
  o.field_disturbed = true;
  o.heading_sigma_deg = 14.2;
  ProfileOutput out;
  p.on_sample(o, t0 + 37ms, out);
  const auto h = on_sample::headings(out, p.ids());
  ASSERT_EQ(h.size(), 1u);
  ASSERT_TRUE(h[0].heading_deg);
  EXPECT_NEAR(*h[0].heading_deg, 211.5, 0.01);
  EXPECT_EQ(h[0].sensor_state, cgw::can::SensorState::field_disturbed);

  std::optional<cgw::gateway::CarrierOutputs> latest = o;
  GatewaySnapshot g;
  g.latest = &latest;
  g.sensor_state = cgw::can::SensorState::ok;
  ProfileOutput tick;
  p.on_tick(g, t0 + 1s, tick);
  bool health_seen = false;
  for (const auto& f : tick.frames) {
    if (auto m = cgw::can::decode<cgw::can::GatewayHealthMsg>(f.frame, p.ids())) {
      EXPECT_EQ(m->sensor_state, cgw::can::SensorState::field_disturbed);
      health_seen = true;
    }
  }
  EXPECT_TRUE(health_seen);
}

}  // namespace native_profile_test
