// The J1939 profile (gateway/profiles/j1939_profile.hpp) driven with `now`: the claim goes to the
// J1939 stack before any data; a lost claim moves everything to a new address in 128..247;
// commands from any source address are answered to it; requests are answered or NACKed; DM1
// carries the active DTCs (two of them here, so more than 8 bytes: the stack sends BAM) and DM2
// the cleared ones.
#include "gateway/profiles/j1939_profile.hpp"

#include <gtest/gtest.h>

#include "can/j1939/diagnostics.hpp"
#include "can/j1939/native_payloads.hpp"
#include "can/j1939/standard_pgns.hpp"

namespace {

using namespace std::chrono_literals;
using cgw::can::j1939::J1939Message;
using cgw::gateway::CarrierOutputs;
using cgw::gateway::Command;
using cgw::gateway::GatewayConfig;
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

  GatewayConfig config_;
  ProfileContext context_;
  std::optional<CarrierOutputs> latest_;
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

}  // namespace
