// The J1939 profile (gateway/profiles/j1939_profile.hpp) driven with `now`: the claim goes to the
// J1939 stack before any data; a lost claim moves everything to a new address in 128..247;
// commands from any source address are answered to it; requests are answered or NACKed; DM1
// carries the active DTCs (two of them here, so more than 8 bytes: the stack sends BAM) and DM2
// the cleared ones; the integrity report goes out as CompassIntegrity on 0xFF4A and its
// conditions become DTCs at once.
#include "gateway/profiles/j1939_profile.hpp"

#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "can/j1939/diagnostics.hpp"
#include "can/j1939/native_payloads.hpp"
#include "can/j1939/standard_pgns.hpp"

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace j1939_profile_test {
namespace {

using namespace std::chrono_literals;
using cgw::can::j1939::J1939Message;
using cgw::gateway::CarrierOutputs;
using cgw::gateway::Command;
using cgw::gateway::GatewayConfig;
using cgw::gateway::IntegrityChanges;
using cgw::gateway::IntegrityReport;
using cgw::gateway::MalformedCommand;
using cgw::gateway::SendAck;
using cgw::gateway::profiles::Clock;
using cgw::gateway::profiles::GatewaySnapshot;
using cgw::gateway::profiles::J1939Profile;
using cgw::gateway::profiles::ProfileContext;
using cgw::gateway::profiles::ProfileOutput;
namespace j = cgw::can::j1939;

const Clock::time_point t0{std::chrono::seconds(100)};

J1939Message message(std::uint32_t pgn, std::uint8_t from, std::uint8_t to,
                     std::vector<std::uint8_t> data) {
  J1939Message m;
  m.pgn = pgn;
  m.source = from;
  m.destination = to;
  m.assign(data);
  return m;
}

J1939Message claim(std::uint8_t from, std::uint64_t name) {
  std::vector<std::uint8_t> d(8);
  for (std::size_t i = 0; i < 8; ++i)
    d[i] = static_cast<std::uint8_t>(name >> (8 * i));
  return message(60928, from, 255, d);
}

J1939Message request(std::uint32_t pgn, std::uint8_t from, std::uint8_t to) {
  return message(59904, from, to,
                 {static_cast<std::uint8_t>(pgn), static_cast<std::uint8_t>(pgn >> 8),
                  static_cast<std::uint8_t>(pgn >> 16)});
}

const J1939Message* find(const ProfileOutput& out, std::uint32_t pgn) {
  for (const auto& m : out.j1939_messages)
    if (m.pgn == pgn) return &m;
  return nullptr;
}

std::vector<const J1939Message*> all_of(const ProfileOutput& out, std::uint32_t pgn) {
  std::vector<const J1939Message*> v;
  for (const auto& m : out.j1939_messages)
    if (m.pgn == pgn) v.push_back(&m);
  return v;
}

// The CompassIntegrity pages of `out` (PGN 0xFF4A), decoded page by page.
struct Pages {
  std::vector<cgw::can::CompassIntegrityMountMsg> mount;
  std::vector<cgw::can::CompassIntegrityTiltMsg> tilt;
  std::vector<cgw::can::CompassIntegrityDisturbanceMsg> disturbance;
  std::size_t frames = 0;
};
Pages integrity_pages(const ProfileOutput& out) {
  Pages p;
  for (const J1939Message* m : all_of(out, 0xFF4A)) {
    ++p.frames;
    EXPECT_EQ(m->destination, j::kGlobalAddress);
    EXPECT_EQ(m->priority, 6);
    if (auto v = j::decode_native<cgw::can::CompassIntegrityMountMsg>(m->payload()))
      p.mount.push_back(*v);
    if (auto v = j::decode_native<cgw::can::CompassIntegrityTiltMsg>(m->payload()))
      p.tilt.push_back(*v);
    if (auto v = j::decode_native<cgw::can::CompassIntegrityDisturbanceMsg>(m->payload()))
      p.disturbance.push_back(*v);
  }
  return p;
}

constexpr double kRadPerDeg = 3.141592653589793 / 180.0;

// A report against a known reference: the monitor's magnetic estimate alpha 2.61 +- 0.14,
// beta -0.68 +- 0.12 deg after 2880 deg of turning, the tilt estimate alpha 1.1, beta -0.4.
IntegrityReport integrity_report() {
  IntegrityReport r;
  r.reference_known = true;
  r.samples = 5000;
  r.mount.state = cgw::calib::MountState::consistent;
  cgw::calib::MountEstimate e;
  e.misalignment.alpha_rad = 2.61 * kRadPerDeg;
  e.misalignment.beta_rad = -0.68 * kRadPerDeg;
  e.sigma_alpha_rad = 0.14 * kRadPerDeg;
  e.sigma_beta_rad = 0.12 * kRadPerDeg;
  r.mount.magnetic = e;
  e.misalignment.alpha_rad = 1.1 * kRadPerDeg;
  e.misalignment.beta_rad = -0.4 * kRadPerDeg;
  r.mount.tilt = e;
  r.mount.window_turning_deg = 2880.0;
  r.disturbance.heading_sigma_deg = 0.95;
  return r;
}

void disturb(IntegrityReport& r, bool disturbed) {
  r.disturbance.disturbed = disturbed;
  if (disturbed) ++r.disturbance.disturbances;
  r.disturbance.magnitude_deviation = disturbed ? 4.9 : 0.1;
  r.disturbance.inclination_deviation_deg = disturbed ? -2.1 : 0.0;
  r.disturbance.heading_sigma_deg = disturbed ? 14.2 : 0.95;
}

// The active DTCs of the DM1 in `out` as (SPN, FMI, OC); nullopt when there is none.
struct Dm1 {
  std::vector<std::tuple<std::uint32_t, int, int>> dtcs;
  j::Lamp amber = j::Lamp::off;
};
std::optional<Dm1> dm1_of(const ProfileOutput& out) {
  const J1939Message* m = find(out, 65226);
  if (!m) return std::nullopt;
  const auto d = j::decode_dm(m->payload());
  EXPECT_TRUE(d);
  if (!d) return std::nullopt;
  Dm1 r;
  r.amber = d->lamps.amber_warning;
  for (const auto& dtc : d->active())
    r.dtcs.emplace_back(dtc.spn, dtc.fmi, dtc.occurrence_count);
  return r;
}

class J1939ProfileTest : public ::testing::Test {
 protected:
  J1939ProfileTest() {
    config_.can.profile = cgw::gateway::ProfileKind::j1939;
    config_.j1939.identity_number = 4242;
    context_.stable_identity = "test";
  }

  J1939Profile claimed() {
    J1939Profile p(config_, context_, t0);
    ProfileOutput out;
    p.start(t0, out);
    ProfileOutput later;
    p.on_tick(snapshot(), t0 + 251ms, later);
    EXPECT_TRUE(p.claimer().may_send_data());
    return p;
  }

  GatewaySnapshot snapshot(cgw::can::SensorState s = cgw::can::SensorState::ok) {
    GatewaySnapshot g;
    g.latest = &latest_;
    g.sensor_state = s;
    g.calibration_active = true;
    g.calibration_file = cgw::can::CalibrationFileState::ok;
    return g;
  }

  void sample(double heading_deg, Clock::time_point t) {
    CarrierOutputs o;
    o.sample_time = t;
    o.heading_deg = heading_deg;
    o.pitch_deg = 2.0;
    o.roll_deg = -3.0;
    o.compensated = true;
    latest_ = o;
  }

  // A snapshot with the integrity report report_.
  GatewaySnapshot integrity_snapshot() {
    GatewaySnapshot g = snapshot();
    g.integrity = &report_;
    return g;
  }

  GatewayConfig config_;
  ProfileContext context_;
  std::optional<CarrierOutputs> latest_;
  IntegrityReport report_ = integrity_report();
};

TEST_F(J1939ProfileTest, ClaimsThroughTheStackBeforeAnyData) {
  J1939Profile p(config_, context_, t0);
  ProfileOutput out;
  p.start(t0, out);
  ASSERT_EQ(out.j1939_claims.size(), 1u);
  EXPECT_EQ(out.j1939_claims[0], 128);
  EXPECT_TRUE(out.j1939_messages.empty());
  sample(90.0, t0 + 50ms);
  ProfileOutput early;
  p.on_tick(snapshot(), t0 + 200ms, early);
  EXPECT_TRUE(early.j1939_messages.empty());
  ProfileOutput late;
  p.on_tick(snapshot(), t0 + 300ms, late);
  EXPECT_EQ(late.persist_address, 128);
  const J1939Message* vds = find(late, 65256);
  ASSERT_TRUE(vds);
  const auto d = j::decode_vehicle_direction_speed(vds->payload());
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d->compass_bearing_deg, 90.0, 1.0 / 128);
  EXPECT_NEAR(*d->pitch_deg, 2.0, 1.0 / 128);
  EXPECT_EQ(vds->priority, 6);
  const J1939Message* ssi = find(late, 61459);
  ASSERT_TRUE(ssi);
  EXPECT_EQ(ssi->priority, 3);
  const auto s = j::decode_slope_sensor_information(ssi->payload());
  ASSERT_TRUE(s);
  EXPECT_NEAR(*s->roll_deg, -3.0, 0.002);
  EXPECT_EQ(s->compensated, true);
}

TEST_F(J1939ProfileTest, ALowerNameMovesUsWithinTheSelfConfigurableRange) {
  J1939Profile p = claimed();
  ProfileOutput out;
  p.on_j1939(claim(128, 1), t0 + 1s, out);
  ASSERT_EQ(out.j1939_claims.size(), 1u);
  EXPECT_GE(out.j1939_claims[0], 129);
  EXPECT_LE(out.j1939_claims[0], 247);
  EXPECT_FALSE(p.claimer().may_send_data());
}

TEST_F(J1939ProfileTest, CommandsFromAnySourceAreAnsweredToIt) {
  J1939Profile p = claimed();
  ProfileOutput in;
  p.on_j1939(message(61184, 0x33, 128, {6, 7, 0xFF, 0xFF, 0, 0, 0, 0}), t0 + 1s, in);
  ASSERT_EQ(in.session_events.size(), 1u);
  EXPECT_EQ(std::get<Command>(in.session_events[0]).sequence, 7);
  SendAck a;
  a.opcode_raw = 6;
  a.sequence = 7;
  ProfileOutput ack;
  p.on_ack(a, ack);
  ASSERT_EQ(ack.j1939_messages.size(), 1u);
  EXPECT_EQ(ack.j1939_messages[0].pgn, 61184u);
  EXPECT_EQ(ack.j1939_messages[0].destination, 0x33);

  ProfileOutput bad;
  p.on_j1939(message(61184, 0x33, 128, {6, 7, 0xFF}), t0 + 1s, bad);
  ASSERT_EQ(bad.session_events.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<MalformedCommand>(bad.session_events[0]));

  ProfileOutput other;
  p.on_j1939(message(61184, 0x33, 129, {6, 7, 0xFF, 0xFF, 0, 0, 0, 0}), t0 + 1s, other);
  EXPECT_TRUE(other.session_events.empty());
}

TEST_F(J1939ProfileTest, RequestsAreAnsweredOrNacked) {
  J1939Profile p = claimed();
  sample(45.0, t0 + 900ms);
  ProfileOutput tick;
  p.on_tick(snapshot(), t0 + 1s, tick);
  ProfileOutput vds;
  p.on_j1939(request(65256, 0x33, 128), t0 + 1s, vds);
  EXPECT_TRUE(find(vds, 65256));
  ProfileOutput nack;
  p.on_j1939(request(65262, 0x33, 128), t0 + 1s, nack);  // engine temperature: not ours
  const J1939Message* ack = find(nack, 59392);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->data[0], 1);     // NACK
  EXPECT_EQ(ack->data[4], 0x33);  // the address that asked
  ProfileOutput global;
  p.on_j1939(request(65262, 0x33, 255), t0 + 1s, global);
  EXPECT_TRUE(global.j1939_messages.empty());
}

TEST_F(J1939ProfileTest, Dm1CarriesTheActiveDtcsAndDm2TheClearedOnes) {
  J1939Profile p = claimed();
  GatewaySnapshot g = snapshot(cgw::can::SensorState::disconnected);
  g.calibration_active = false;
  ProfileOutput out;
  p.on_tick(g, t0 + 1s, out);  // DM1 is due after 1 s
  const J1939Message* dm1 = find(out, 65226);
  ASSERT_TRUE(dm1);
  EXPECT_EQ(dm1->size, 10u);  // lamps + two DTCs: transport protocol (BAM) in the stack
  const auto d = j::decode_dm(dm1->payload());
  ASSERT_TRUE(d);
  ASSERT_EQ(d->dtc_count, 2u);
  EXPECT_EQ(d->lamps.amber_warning, j::Lamp::on);
  EXPECT_EQ(d->dtcs[0].spn, 520192u);
  EXPECT_EQ(d->dtcs[0].fmi, 5);
  EXPECT_EQ(d->dtcs[0].occurrence_count, 1);
  EXPECT_EQ(d->dtcs[1].spn, 520195u);

  // The compass comes back: DM1 says no fault, DM2 lists the disconnection with its count.
  sample(10.0, t0 + 1900ms);
  GatewaySnapshot ok = snapshot();
  ok.calibration_active = false;
  ProfileOutput out2;
  p.on_tick(ok, t0 + 2s, out2);
  const auto d2 = j::decode_dm(find(out2, 65226)->payload());
  ASSERT_TRUE(d2);
  ASSERT_EQ(d2->dtc_count, 1u);
  EXPECT_EQ(d2->dtcs[0].spn, 520195u);
  ProfileOutput dm2;
  p.on_j1939(request(65227, 0x33, 128), t0 + 2s, dm2);
  const J1939Message* m2 = find(dm2, 65227);
  ASSERT_TRUE(m2);
  const auto prev = j::decode_dm(m2->payload());
  ASSERT_TRUE(prev);
  ASSERT_EQ(prev->dtc_count, 1u);
  EXPECT_EQ(prev->dtcs[0].spn, 520192u);
  EXPECT_EQ(prev->dtcs[0].occurrence_count, 1);
}

TEST_F(J1939ProfileTest, CommandedAddressIsObeyedOnlyWhenAllowed) {
  const auto commanded = [](std::uint64_t name, std::uint8_t address) {
    std::vector<std::uint8_t> d(9);
    for (std::size_t i = 0; i < 8; ++i)
      d[i] = static_cast<std::uint8_t>(name >> (8 * i));
    d[8] = address;
    return message(65240, 0x33, 255, d);
  };
  {
    J1939Profile p = claimed();  // accept_commanded_address = false (default)
    ProfileOutput out;
    p.on_j1939(commanded(p.j1939_name(), 200), t0 + 1s, out);
    EXPECT_TRUE(out.j1939_claims.empty());
    EXPECT_EQ(p.claimer().address(), 128);
  }
  config_.j1939.accept_commanded_address = true;
  J1939Profile p = claimed();
  ProfileOutput other;
  p.on_j1939(commanded(p.j1939_name() + 1, 200), t0 + 1s, other);  // not our NAME
  EXPECT_TRUE(other.j1939_claims.empty());
  ProfileOutput out;
  p.on_j1939(commanded(p.j1939_name(), 200), t0 + 1s, out);
  ASSERT_EQ(out.j1939_claims.size(), 1u);
  EXPECT_EQ(out.j1939_claims[0], 200);
}

TEST_F(J1939ProfileTest, ATickWithoutAFreshSampleSendsNotAvailableNotARepeat) {
  J1939Profile p = claimed();  // its tick at t0 + 251 ms sent 65256; the next is due at 351 ms
  sample(90.0, t0 + 340ms);
  ProfileOutput first;
  p.on_tick(snapshot(), t0 + 360ms, first);
  ASSERT_TRUE(find(first, 65256));
  EXPECT_TRUE(
      j::decode_vehicle_direction_speed(find(first, 65256)->payload())->compass_bearing_deg);
  ProfileOutput second;  // no new sample since
  p.on_tick(snapshot(), t0 + 460ms, second);
  ASSERT_TRUE(find(second, 65256));
  ASSERT_TRUE(find(second, 61459));
  EXPECT_FALSE(
      j::decode_vehicle_direction_speed(find(second, 65256)->payload())->compass_bearing_deg);
  EXPECT_FALSE(j::decode_slope_sensor_information(find(second, 61459)->payload())->pitch_deg);
}

// Issue 11, item 1: the budget in front of on_j1939 names who asked for an answer.
TEST_F(J1939ProfileTest, ACommandFloodIsBudgetedBySenderAnswerSourceNamesIt) {
  J1939Profile p = claimed();
  EXPECT_EQ(p.answer_source(message(61184, 0x33, 128, {6, 7, 0xFF, 0xFF, 0, 0, 0, 0})), 0x33);
  EXPECT_EQ(p.answer_source(message(61184, 0x34, 128, {6})), 0x34) << "malformed: answered too";
  EXPECT_EQ(p.answer_source(message(59904, 0x35, 255, {0xE8, 0xFE, 0x00})), 0x35);
  EXPECT_EQ(p.answer_source(message(59904, 0x36, 128, {0xE8, 0xFE, 0x00})), 0x36);
  EXPECT_FALSE(p.answer_source(message(59904, 0x36, 129, {0xE8, 0xFE, 0x00})));
  EXPECT_FALSE(p.answer_source(message(61184, 0x33, 129, {6, 7, 0xFF, 0xFF, 0, 0, 0, 0})));
  EXPECT_FALSE(p.answer_source(claim(0x50, 1234)));
}

// Issue 12 "Counters that count": the cumulative GatewayCounters and GatewayDrops on their
// Proprietary B PGNs 0xFF48/0xFF49, once a second, and on request.
TEST_F(J1939ProfileTest, CountersThatCountOnProprietaryBEverySecond) {
  J1939Profile p = claimed();
  GatewaySnapshot g = snapshot();
  g.serial_lines_accepted = (std::uint64_t{1} << 32) + 5;  // wraps modulo 2^32
  g.serial_lines_rejected = 2;
  g.can_rx_dropped_kernel = 3;
  g.commands_dropped_budget = 70000;  // wraps modulo 2^16
  g.can_frames_dropped = 4;
  g.commands_rejected = 6;
  ProfileOutput out;
  p.on_tick(g, t0 + 1s, out);
  const J1939Message* counters = find(out, 0xFF48);
  const J1939Message* drops = find(out, 0xFF49);
  ASSERT_TRUE(counters);
  ASSERT_TRUE(drops);
  EXPECT_EQ(counters->destination, j::kGlobalAddress);
  EXPECT_EQ(counters->priority, 6);
  const auto c = j::decode_native<cgw::can::GatewayCountersMsg>(counters->payload());
  ASSERT_TRUE(c);
  EXPECT_EQ(c->serial_lines_accepted, 5u);
  EXPECT_EQ(c->serial_lines_rejected, 2u);
  const auto d = j::decode_native<cgw::can::GatewayDropsMsg>(drops->payload());
  ASSERT_TRUE(d);
  EXPECT_EQ(*d, (cgw::can::GatewayDropsMsg{3, 70000 - 65536, 4, 6}));
  ProfileOutput between;
  p.on_tick(g, t0 + 1500ms, between);
  EXPECT_FALSE(find(between, 0xFF48));

  ProfileOutput asked;
  p.on_j1939(request(0xFF49, 0x33, 128), t0 + 1600ms, asked);
  ASSERT_TRUE(find(asked, 0xFF49));
}

// Issue 12: J1939 keeps its fixed repetition rates by default; --tx-mode on-sample sends 65256
// and the native heading with the sample that made them.
TEST_F(J1939ProfileTest, SendOnSampleIsAvailableButNotTheDefault) {
  {
    J1939Profile p = claimed();
    sample(45.0, t0 + 300ms);
    ProfileOutput out;
    p.on_sample(*latest_, t0 + 300ms, out);
    EXPECT_FALSE(find(out, 65256)) << "schedule by default: the tick sends it";
  }
  config_.rates.tx_mode = cgw::gateway::TxMode::on_sample;
  latest_.reset();
  J1939Profile p = claimed();
  sample(45.0, t0 + 300ms);
  ProfileOutput out;
  p.on_sample(*latest_, t0 + 300ms, out);
  const auto* vds = find(out, 65256);
  ASSERT_TRUE(vds);
  EXPECT_NEAR(*j::decode_vehicle_direction_speed(vds->payload())->compass_bearing_deg, 45.0, 0.01);
  EXPECT_TRUE(find(out, 0xFF40)) << "the native heading too";
}

// Two lines of one read share its clock reading; on sample each is its own fresh sample.
TEST_F(J1939ProfileTest, TwoLinesOfOneReadEachGoOutWithTheirHeading) {
  config_.rates.tx_mode = cgw::gateway::TxMode::on_sample;
  config_.j1939.vds_hz = 100.0;
  J1939Profile p = claimed();
  ProfileOutput out;
  sample(45.0, t0 + 300ms);
  latest_->sample_number = 3;
  p.on_sample(*latest_, t0 + 300ms, out);
  sample(46.0, t0 + 300ms);
  latest_->sample_number = 4;
  p.on_sample(*latest_, t0 + 300ms, out);
  std::vector<double> bearings;
  for (const auto& m : out.j1939_messages)
    if (m.pgn == 65256)
      if (auto v = j::decode_vehicle_direction_speed(m.payload()); v && v->compass_bearing_deg)
        bearings.push_back(*v->compass_bearing_deg);
  ASSERT_EQ(bearings.size(), 2u);
  EXPECT_NEAR(bearings[1], 46.0, 0.01);
}

// Issue 15: CompassIntegrity on Proprietary B 0xFF4A like the other native messages: its three
// pages every second, a changed page at once, the three on request.
TEST_F(J1939ProfileTest, IntegrityPagesEverySecondAChangedPageAtOnceAllOnRequest) {
  J1939Profile p = claimed();
  IntegrityReport& r = report_;
  const GatewaySnapshot g = integrity_snapshot();
  ProfileOutput second;
  p.on_tick(g, t0 + 1s, second);
  const Pages all = integrity_pages(second);
  EXPECT_EQ(all.frames, 3u);
  ASSERT_EQ(all.mount.size(), 1u);
  ASSERT_EQ(all.tilt.size(), 1u);
  ASSERT_EQ(all.disturbance.size(), 1u);
  EXPECT_EQ(all.mount[0].state, cgw::can::MountState::consistent);
  EXPECT_NEAR(*all.mount[0].alpha_deg, 2.61, 0.01);
  EXPECT_NEAR(*all.mount[0].beta_deg, -0.68, 0.01);
  EXPECT_NEAR(*all.mount[0].sigma_alpha_deg, 0.14, 0.01);
  EXPECT_NEAR(*all.mount[0].window_turning_deg, 2880.0, 1.0);
  EXPECT_NEAR(*all.tilt[0].alpha_deg, 1.1, 0.01);
  EXPECT_FALSE(all.tilt[0].estimates_disagree);
  EXPECT_FALSE(all.disturbance[0].disturbed);
  EXPECT_NEAR(*all.disturbance[0].heading_sigma_deg, 0.95, 0.05);

  ProfileOutput between;
  p.on_tick(g, t0 + 1500ms, between);
  EXPECT_EQ(integrity_pages(between).frames, 0u);

  r.mount.state = cgw::calib::MountState::shift_suspected;
  IntegrityChanges c;
  c.mount_state = true;
  ProfileOutput changed;
  p.on_integrity(r, c, t0 + 1600ms, changed);
  const Pages one = integrity_pages(changed);
  EXPECT_EQ(one.frames, 1u);
  ASSERT_EQ(one.mount.size(), 1u);
  EXPECT_EQ(one.mount[0].state, cgw::can::MountState::shift_suspected);

  ProfileOutput asked;
  p.on_j1939(request(0xFF4A, 0x33, 128), t0 + 1700ms, asked);
  const Pages answer = integrity_pages(asked);
  EXPECT_EQ(answer.frames, 3u);
  ASSERT_EQ(answer.mount.size(), 1u);
  EXPECT_EQ(answer.mount[0].state, cgw::can::MountState::shift_suspected);
  EXPECT_FALSE(find(asked, 59392)) << "supported: no NACK";
}

// Without a reference the pages say NoReference and carry no estimate (the count is kept).
TEST_F(J1939ProfileTest, IntegrityPagesWithoutAReferenceSayNoReference) {
  J1939Profile p = claimed();
  IntegrityReport r;
  r.disturbance.disturbances = 2;
  GatewaySnapshot g = snapshot();
  g.integrity = &r;
  ProfileOutput out;
  p.on_tick(g, t0 + 1s, out);
  const Pages pages = integrity_pages(out);
  ASSERT_EQ(pages.mount.size(), 1u);
  EXPECT_EQ(pages.mount[0].state, cgw::can::MountState::no_reference);
  EXPECT_FALSE(pages.mount[0].alpha_deg);
  ASSERT_EQ(pages.disturbance.size(), 1u);
  EXPECT_EQ(pages.disturbance[0].disturbances, 2u);
  ASSERT_TRUE(dm1_of(out));
  EXPECT_TRUE(dm1_of(out)->dtcs.empty()) << "no reference: no integrity DTC";
}

// While the field is disturbed the Disturbance page also goes every 200 ms (the catalog's fast
// cycle), the profile waking for it; once cleared, only the one-second pages remain.
TEST_F(J1939ProfileTest, TheDisturbancePageEvery200msWhileDisturbed) {
  // Slow data, so that the profile's next wakeup is the Disturbance page's.
  for (double* hz : {&config_.rates.compass_heading_hz, &config_.rates.compass_field_hz,
                     &config_.rates.compass_field_raw_hz, &config_.rates.gateway_health_hz,
                     &config_.j1939.vds_hz, &config_.j1939.ssi_hz})
    *hz = 0.5;
  J1939Profile p = claimed();
  IntegrityReport& r = report_;
  const GatewaySnapshot g = integrity_snapshot();
  ProfileOutput first;
  p.on_tick(g, t0 + 1s, first);
  ASSERT_EQ(integrity_pages(first).frames, 3u);

  disturb(r, true);
  IntegrityChanges c;
  c.disturbance = true;
  ProfileOutput raised;
  p.on_integrity(r, c, t0 + 1100ms, raised);
  const Pages now = integrity_pages(raised);
  EXPECT_EQ(now.frames, 1u);
  ASSERT_EQ(now.disturbance.size(), 1u);
  EXPECT_TRUE(now.disturbance[0].disturbed);
  EXPECT_NEAR(*now.disturbance[0].magnitude_deviation_uT, 4.9, 0.05);
  EXPECT_NEAR(*now.disturbance[0].heading_sigma_deg, 14.2, 0.05);
  EXPECT_EQ(p.next_wakeup(), t0 + 1300ms);

  ProfileOutput early;
  p.on_tick(g, t0 + 1200ms, early);
  EXPECT_EQ(integrity_pages(early).frames, 0u);
  std::vector<Clock::time_point> sent;
  for (auto t = t0 + 1300ms; t < t0 + 2s; t += 100ms) {
    ProfileOutput out;
    p.on_tick(g, t, out);
    const Pages pages = integrity_pages(out);
    EXPECT_EQ(pages.frames, pages.disturbance.size());
    if (!pages.disturbance.empty()) sent.push_back(t);
  }
  EXPECT_EQ(sent,
            (std::vector<Clock::time_point>{t0 + 1300ms, t0 + 1500ms, t0 + 1700ms, t0 + 1900ms}));

  disturb(r, false);
  ProfileOutput cleared;
  p.on_integrity(r, c, t0 + 1950ms, cleared);
  ASSERT_EQ(integrity_pages(cleared).disturbance.size(), 1u);
  EXPECT_FALSE(integrity_pages(cleared).disturbance[0].disturbed);
  ProfileOutput periodic;
  p.on_tick(g, t0 + 2s, periodic);
  EXPECT_EQ(integrity_pages(periodic).frames, 3u);
  EXPECT_EQ(p.next_wakeup(), t0 + 3s) << "cleared: the one-second pages only";
  for (auto t = t0 + 2200ms; t < t0 + 3s; t += 100ms) {
    ProfileOutput out;
    p.on_tick(g, t, out);
    EXPECT_EQ(integrity_pages(out).frames, 0u) << "cleared: no fast cycle";
  }
}

// Issue 15: the integrity conditions are DTCs: raised at once from on_integrity (DM1 sent
// then, at most one such extra DM1 a second), re-evaluated with every periodic DM1 from the
// snapshot's report, cleared with it, and listed in DM2 afterwards.
TEST_F(J1939ProfileTest, IntegrityConditionsAreDtcsRaisedAtOnceAndClearedWithTheReport) {
  J1939Profile p = claimed();
  IntegrityReport& r = report_;
  const GatewaySnapshot g = integrity_snapshot();
  ProfileOutput quiet;
  p.on_tick(g, t0 + 1s, quiet);
  ASSERT_TRUE(dm1_of(quiet));
  EXPECT_TRUE(dm1_of(quiet)->dtcs.empty());
  EXPECT_EQ(dm1_of(quiet)->amber, j::Lamp::off);

  r.mount.state = cgw::calib::MountState::shift_suspected;
  IntegrityChanges shift;
  shift.mount_state = true;
  ProfileOutput raised;
  p.on_integrity(r, shift, t0 + 1200ms, raised);
  const auto d1 = dm1_of(raised);
  ASSERT_TRUE(d1) << "DM1 at once when the active set changes";
  using Dtc = std::tuple<std::uint32_t, int, int>;
  EXPECT_EQ(d1->dtcs, (std::vector<Dtc>{{520197, 13, 1}}));
  EXPECT_EQ(d1->amber, j::Lamp::on);
  ASSERT_FALSE(raised.log_info.empty());
  EXPECT_NE(raised.log_info.back().find("520197/13 (mount shift suspected"), std::string::npos)
      << raised.log_info.back();

  // A second change within the second: the DTC is active at once, the periodic DM1 carries it.
  disturb(r, true);
  r.mount.estimates_disagree = true;
  IntegrityChanges more;
  more.disturbance = true;
  more.disagreement = true;
  ProfileOutput held;
  p.on_integrity(r, more, t0 + 1300ms, held);
  EXPECT_FALSE(dm1_of(held));
  EXPECT_TRUE(p.dtcs().active(j::Fault::field_disturbed));
  ProfileOutput periodic;
  p.on_tick(g, t0 + 2s, periodic);
  const auto d2 = dm1_of(periodic);
  ASSERT_TRUE(d2);
  EXPECT_EQ(d2->dtcs, (std::vector<Dtc>{{520197, 13, 1}, {520197, 2, 1}, {520198, 2, 1}}));

  // Everything clears: DM1 at once says no fault; DM2 lists the three with their counts.
  r = integrity_report();
  IntegrityChanges all;
  all.mount_state = all.disagreement = all.disturbance = true;
  ProfileOutput cleared;
  p.on_integrity(r, all, t0 + 2300ms, cleared);
  const auto d3 = dm1_of(cleared);
  ASSERT_TRUE(d3);
  EXPECT_TRUE(d3->dtcs.empty());
  EXPECT_EQ(d3->amber, j::Lamp::off);
  ProfileOutput dm2;
  p.on_j1939(request(65227, 0x33, 128), t0 + 2400ms, dm2);
  const J1939Message* m2 = find(dm2, 65227);
  ASSERT_TRUE(m2);
  const auto prev = j::decode_dm(m2->payload());
  ASSERT_TRUE(prev);
  EXPECT_EQ(prev->dtc_count, 3u);

  // The periodic check alone raises them too, from the snapshot's report.
  r.mount.state = cgw::calib::MountState::shift_suspected;
  ProfileOutput next;
  p.on_tick(g, t0 + 3s, next);
  const auto d4 = dm1_of(next);
  ASSERT_TRUE(d4);
  EXPECT_EQ(d4->dtcs, (std::vector<Dtc>{{520197, 13, 2}}));
}

// A disturbance alone is listed in DM1 without lighting the amber lamp: it comes and goes with
// the traffic (docs/j1939.md).
TEST_F(J1939ProfileTest, AFieldDisturbanceAloneLightsNoLamp) {
  J1939Profile p = claimed();
  disturb(report_, true);
  GatewaySnapshot g = integrity_snapshot();
  ProfileOutput out;
  p.on_tick(g, t0 + 1s, out);
  const auto d = dm1_of(out);
  ASSERT_TRUE(d);
  using Dtc = std::tuple<std::uint32_t, int, int>;
  EXPECT_EQ(d->dtcs, (std::vector<Dtc>{{520198, 2, 1}}));
  EXPECT_EQ(d->amber, j::Lamp::off);
  // With another DTC the lamp is on.
  g.calibration_active = false;
  ProfileOutput both;
  p.on_tick(g, t0 + 2s, both);
  ASSERT_TRUE(dm1_of(both));
  EXPECT_EQ(dm1_of(both)->dtcs.size(), 2u);
  EXPECT_EQ(dm1_of(both)->amber, j::Lamp::on);
}

// Before the claim stands nothing leaves, integrity pages and DM1 included.
TEST_F(J1939ProfileTest, NoIntegrityFrameBeforeTheClaimStands) {
  J1939Profile p(config_, context_, t0);
  ProfileOutput started;
  p.start(t0, started);
  IntegrityReport r = integrity_report();
  disturb(r, true);
  IntegrityChanges c;
  c.disturbance = true;
  ProfileOutput out;
  p.on_integrity(r, c, t0 + 100ms, out);
  EXPECT_TRUE(out.j1939_messages.empty());
}

}  // namespace

}  // namespace j1939_profile_test
