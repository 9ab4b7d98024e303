// The NMEA 2000 profile (gateway/profiles/nmea2000_profile.hpp) driven directly with `now`:
// address claim before any data, moving on a lost claim, SIDs shared per sample, reference and
// variation as they really are, commands answered to their sender, requests answered or NAKed,
// and bad or foreign frames changing nothing; a heading of a disturbed field goes as not
// available unless configured otherwise. Frames are decoded with the can/nmea2000 codecs.
#include "gateway/profiles/nmea2000_profile.hpp"

#include <gtest/gtest.h>

#include "can/netmgmt/iso_name.hpp"
#include "can/nmea2000/n2k_id.hpp"
#include "can/nmea2000/proprietary.hpp"
#include "can/nmea2000/standard_pgns.hpp"

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace nmea2000_profile_test {
namespace {

using namespace std::chrono_literals;
using cgw::can::ReceivedFrame;
using cgw::gateway::CarrierOutputs;
using cgw::gateway::Command;
using cgw::gateway::GatewayConfig;
using cgw::gateway::MalformedCommand;
using cgw::gateway::PublishStatus;
using cgw::gateway::SendAck;
using cgw::gateway::profiles::Clock;
using cgw::gateway::profiles::GatewaySnapshot;
using cgw::gateway::profiles::Nmea2000Profile;
using cgw::gateway::profiles::ProfileContext;
using cgw::gateway::profiles::ProfileOutput;
namespace n2k = cgw::can::n2k;

const Clock::time_point t0{std::chrono::seconds(100)};

std::vector<n2k::N2kId> ids_of(const ProfileOutput& out) {
  std::vector<n2k::N2kId> v;
  for (const auto& f : out.frames)
    v.push_back(*n2k::parse_can_id(f.frame.can_id));
  return v;
}

std::size_t count_pgn(const ProfileOutput& out, std::uint32_t pgn) {
  std::size_t n = 0;
  for (const auto& id : ids_of(out))
    n += id.pgn == pgn ? 1 : 0;
  return n;
}

template <class M>
std::vector<n2k::Received<M>> decoded(const ProfileOutput& out) {
  std::vector<n2k::Received<M>> v;
  for (const auto& f : out.frames)
    if (auto d = n2k::decode<M>(f.frame)) v.push_back(*d);
  return v;
}

ReceivedFrame frame(const can_frame& f) {
  ReceivedFrame r;
  r.frame = f;
  return r;
}

can_frame claim_from(std::uint8_t sa, std::uint64_t name) {
  n2k::N2kRoute r;
  r.source = sa;
  return n2k::encode(n2k::IsoAddressClaim{name}, r);
}

can_frame request(std::uint32_t pgn, std::uint8_t from, std::uint8_t to) {
  n2k::N2kRoute r;
  r.source = from;
  r.destination = to;
  return n2k::encode(n2k::IsoRequest{pgn}, r);
}

can_frame command(std::uint8_t from, std::uint8_t to, std::uint8_t opcode, std::uint8_t seq,
                  std::uint16_t mfr = 2046) {
  cgw::can::GatewayCommandMsg m;
  m.opcode = static_cast<cgw::can::Opcode>(opcode);
  m.sequence = seq;
  m.argument = 0;
  n2k::N2kRoute r;
  r.source = from;
  r.destination = to;
  return n2k::encode(m, r, mfr);
}

class Nmea2000ProfileTest : public ::testing::Test {
 protected:
  Nmea2000ProfileTest() {
    config_.can.profile = cgw::gateway::ProfileKind::nmea2000;
    config_.nmea2000.unique_number = 1000;
    context_.stable_identity = "test";
  }

  // A started profile that has claimed its address (35) at t0 + 250 ms.
  Nmea2000Profile claimed() {
    Nmea2000Profile p(config_, context_, t0);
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
    g.declination_east_deg = declination_;
    return g;
  }

  CarrierOutputs sample(double heading_deg, Clock::time_point t,
                        cgw::can::HeadingReference ref = cgw::can::HeadingReference::magnetic) {
    CarrierOutputs o;
    o.sample_time = t;
    o.heading_deg = heading_deg;
    o.pitch_deg = 2.0;
    o.roll_deg = -3.0;
    o.reference = ref;
    o.field_body_uT = Eigen::Vector3d(20, 0, 45);
    o.field_sensor_uT = Eigen::Vector3d(19, 1, 45);
    latest_ = o;
    return o;
  }

  // A sample the field disturbance detector flagged (gateway/pipeline/integrity_monitor.hpp).
  CarrierOutputs disturbed_sample(double heading_deg, Clock::time_point t) {
    CarrierOutputs o = sample(heading_deg, t);
    o.field_disturbed = true;
    o.heading_sigma_deg = 14.2;
    latest_ = o;
    return o;
  }

  GatewayConfig config_;
  ProfileContext context_;
  std::optional<CarrierOutputs> latest_;
  std::optional<double> declination_;
};

TEST_F(Nmea2000ProfileTest, ClaimsItsPreferredAddressAndSendsNoDataBefore250ms) {
  Nmea2000Profile p(config_, context_, t0);
  ProfileOutput out;
  p.start(t0, out);
  ASSERT_EQ(out.frames.size(), 1u);
  const auto claim = n2k::decode<n2k::IsoAddressClaim>(out.frames[0].frame);
  ASSERT_TRUE(claim);
  EXPECT_EQ(claim->id.source, 35);
  EXPECT_EQ(claim->id.destination, 255);
  EXPECT_EQ(claim->message.name, p.own_name());
  const auto name = cgw::can::netmgmt::unpack(p.own_name());
  EXPECT_EQ(name.identity_number, 1000u);
  EXPECT_EQ(name.manufacturer_code, 2046);
  EXPECT_EQ(name.function, 160);
  EXPECT_EQ(name.vehicle_system, 40);
  EXPECT_EQ(name.industry_group, 4);
  EXPECT_TRUE(name.arbitrary_address_capable);

  sample(10.0, t0 + 100ms);
  ProfileOutput early;
  p.on_tick(snapshot(), t0 + 200ms, early);  // 127250 is due, but the claim has not stood yet
  EXPECT_TRUE(early.frames.empty());
  EXPECT_EQ(p.next_wakeup(), t0 + 250ms);

  ProfileOutput late;
  p.on_tick(snapshot(), t0 + 300ms, late);
  EXPECT_EQ(late.persist_address, 35);
  EXPECT_EQ(count_pgn(late, n2k::kPgnVesselHeading), 1u);
  for (const auto& id : ids_of(late))
    EXPECT_EQ(id.source, 35);
}

TEST_F(Nmea2000ProfileTest, AKeptAddressIsClaimedFirst) {
  context_.kept_address = 77;
  Nmea2000Profile p(config_, context_, t0);
  ProfileOutput out;
  p.start(t0, out);
  ASSERT_EQ(out.frames.size(), 1u);
  EXPECT_EQ(ids_of(out)[0].source, 77);
}

TEST_F(Nmea2000ProfileTest, ALowerNameTakesTheAddressAndTheDataMoveWithTheNewClaim) {
  Nmea2000Profile p = claimed();
  ProfileOutput lost;
  p.on_frame(frame(claim_from(35, 1)), t0 + 1s, lost);  // NAME 1 beats anything
  const auto claims = decoded<n2k::IsoAddressClaim>(lost);
  ASSERT_EQ(claims.size(), 1u);
  const std::uint8_t moved = claims[0].id.source;
  EXPECT_NE(moved, 35);
  EXPECT_FALSE(p.claimer().may_send_data());

  sample(10.0, t0 + 1100ms);
  ProfileOutput waiting;
  p.on_tick(snapshot(), t0 + 1200ms, waiting);
  EXPECT_TRUE(waiting.frames.empty());  // nothing leaves while the new claim is young

  ProfileOutput after;
  p.on_tick(snapshot(), t0 + 1251ms, after);
  EXPECT_EQ(after.persist_address, moved);
  sample(11.0, t0 + 1300ms);
  ProfileOutput data;
  p.on_tick(snapshot(), t0 + 1400ms, data);
  ASSERT_GE(count_pgn(data, n2k::kPgnVesselHeading), 1u);
  for (const auto& id : ids_of(data))
    EXPECT_EQ(id.source, moved);
}

TEST_F(Nmea2000ProfileTest, AHigherNameIsAnsweredWithOurClaimAndWeKeepSending) {
  Nmea2000Profile p = claimed();
  ProfileOutput out;
  p.on_frame(frame(claim_from(35, ~std::uint64_t{0} - 1)), t0 + 1s, out);
  const auto claims = decoded<n2k::IsoAddressClaim>(out);
  ASSERT_EQ(claims.size(), 1u);
  EXPECT_EQ(claims[0].id.source, 35);
  EXPECT_TRUE(p.claimer().may_send_data());
}

TEST_F(Nmea2000ProfileTest, FramesOfOneSampleShareTheirSid) {
  config_.nmea2000.attitude_hz = 10.0;
  config_.rates.tx_mode = cgw::gateway::TxMode::schedule;  // on sample: the next test
  Nmea2000Profile p = claimed();
  ProfileOutput ignored;
  p.on_sample(sample(10.0, t0 + 300ms), t0 + 300ms, ignored);
  p.on_sample(sample(11.0, t0 + 350ms), t0 + 350ms, ignored);
  ProfileOutput out;
  p.on_tick(snapshot(), t0 + 400ms, out);
  const auto h = decoded<n2k::VesselHeading>(out);
  const auto r = decoded<n2k::RateOfTurn>(out);
  const auto a = decoded<n2k::Attitude>(out);
  ASSERT_EQ(h.size(), 1u);
  ASSERT_EQ(r.size(), 1u);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_TRUE(h[0].message.sid);
  EXPECT_EQ(h[0].message.sid, r[0].message.sid);
  EXPECT_EQ(h[0].message.sid, a[0].message.sid);
  EXPECT_NEAR(*h[0].message.heading_rad, 11.0 * M_PI / 180.0, 1e-4);
  EXPECT_NEAR(*r[0].message.rate_rad_s, 20.0 * M_PI / 180.0, 1e-6);  // 1 deg in 50 ms
  EXPECT_NEAR(*a[0].message.pitch_rad, 2.0 * M_PI / 180.0, 1e-4);
  EXPECT_NEAR(*a[0].message.roll_rad, -3.0 * M_PI / 180.0, 1e-4);

  // The next sample gets the next SID.
  p.on_sample(sample(12.0, t0 + 450ms), t0 + 450ms, ignored);
  ProfileOutput next;
  p.on_tick(snapshot(), t0 + 500ms, next);
  const auto h2 = decoded<n2k::VesselHeading>(next);
  ASSERT_EQ(h2.size(), 1u);
  EXPECT_EQ(*h2[0].message.sid, static_cast<std::uint8_t>(*h[0].message.sid + 1));
}

TEST_F(Nmea2000ProfileTest, ReferenceAndVariationSayWhatIsTrue) {
  Nmea2000Profile p = claimed();
  ProfileOutput ignored;
  // True at the source (e.g. HDT) stays True; without a declination variation is unknown and
  // no 127258 is sent.
  p.on_sample(sample(100.0, t0 + 300ms, cgw::can::HeadingReference::true_north), t0 + 300ms,
              ignored);
  ProfileOutput out;
  p.on_tick(snapshot(), t0 + 1000ms, out);
  auto h = decoded<n2k::VesselHeading>(out);
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.back().message.reference, n2k::DirectionReference::true_north);
  EXPECT_FALSE(h.back().message.variation_rad);
  EXPECT_EQ(count_pgn(out, n2k::kPgnMagneticVariation), 0u);

  declination_ = -4.5;
  p.on_sample(sample(100.0, t0 + 1050ms), t0 + 1050ms, ignored);
  ProfileOutput with;
  p.on_tick(snapshot(), t0 + 2000ms, with);
  h = decoded<n2k::VesselHeading>(with);
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.back().message.reference, n2k::DirectionReference::magnetic);
  EXPECT_NEAR(*h.back().message.variation_rad, -4.5 * M_PI / 180.0, 1e-4);
  const auto v = decoded<n2k::MagneticVariation>(with);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].message.source, n2k::MagneticVariationSource::manual);
  EXPECT_NEAR(*v[0].message.variation_rad, -4.5 * M_PI / 180.0, 1e-4);
}

TEST_F(Nmea2000ProfileTest, AStaleSensorSendsNotAvailable) {
  config_.rates.tx_mode = cgw::gateway::TxMode::schedule;  // a tick after the sample
  Nmea2000Profile p = claimed();
  ProfileOutput ignored;
  p.on_sample(sample(10.0, t0 + 300ms), t0 + 300ms, ignored);
  ProfileOutput out;
  p.on_tick(snapshot(cgw::can::SensorState::no_data), t0 + 400ms, out);
  const auto h = decoded<n2k::VesselHeading>(out);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_FALSE(h[0].message.heading_rad);
  EXPECT_FALSE(h[0].message.sid);
  const auto r = decoded<n2k::RateOfTurn>(out);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].message.rate_rad_s);
}

TEST_F(Nmea2000ProfileTest, CommandsAreTakenFromAnySenderAndAnsweredToIt) {
  Nmea2000Profile p = claimed();
  ProfileOutput in;
  p.on_frame(frame(command(0x42, 35, 6, 9)), t0 + 1s, in);
  ASSERT_EQ(in.session_events.size(), 1u);
  const auto* c = std::get_if<Command>(&in.session_events[0]);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->sequence, 9);
  EXPECT_EQ(c->opcode, cgw::can::Opcode::request_status);

  SendAck a;
  a.opcode_raw = 6;
  a.sequence = 9;
  ProfileOutput ack;
  p.on_ack(a, ack);
  ASSERT_EQ(ack.frames.size(), 1u);
  const auto d = n2k::decode_proprietary<cgw::can::GatewayCommandAckMsg>(ack.frames[0].frame);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->id.destination, 0x42);
  EXPECT_EQ(d->id.source, 35);
  EXPECT_EQ(d->message.sequence, 9);
  EXPECT_EQ(d->message.result, cgw::can::CommandResult::ok);
}

TEST_F(Nmea2000ProfileTest, MalformedCommandsAreAnsweredForeignOnesIgnored) {
  Nmea2000Profile p = claimed();
  can_frame shortf = command(0x42, 35, 1, 3);
  shortf.len = 5;
  ProfileOutput m;
  p.on_frame(frame(shortf), t0 + 1s, m);
  ASSERT_EQ(m.session_events.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<MalformedCommand>(m.session_events[0]));

  for (const can_frame& f : {command(0x42, 36, 1, 3),           // to another node
                             command(0x42, 35, 1, 3, 1234)}) {  // another manufacturer
    ProfileOutput none;
    p.on_frame(frame(f), t0 + 1s, none);
    EXPECT_TRUE(none.session_events.empty());
    EXPECT_TRUE(none.frames.empty());
  }
  can_frame err{};
  err.can_id = CAN_ERR_FLAG | 0x40;
  ProfileOutput none;
  p.on_frame(frame(err), t0 + 1s, none);
  EXPECT_TRUE(none.session_events.empty());
}

TEST_F(Nmea2000ProfileTest, NoCommandIsTakenBeforeTheClaimStands) {
  Nmea2000Profile p(config_, context_, t0);
  ProfileOutput out;
  p.start(t0, out);
  ProfileOutput in;
  p.on_frame(frame(command(0x42, 35, 6, 1)), t0 + 10ms, in);
  EXPECT_TRUE(in.session_events.empty());
}

TEST_F(Nmea2000ProfileTest, RequestsAreAnsweredOrNakedAsTheStandardSays) {
  Nmea2000Profile p = claimed();
  ProfileOutput info;
  p.on_frame(frame(request(n2k::kPgnProductInformation, 0x42, 35)), t0 + 1s, info);
  EXPECT_EQ(count_pgn(info, n2k::kPgnProductInformation), 20u);  // 134 bytes in fast packets
  for (const auto& f : info.frames)
    EXPECT_EQ(f.cls, cgw::can::TxClass::must_deliver);  // never replaced by one another

  ProfileOutput lists;
  p.on_frame(frame(request(n2k::kPgnPgnList, 0x42, 35)), t0 + 1s, lists);
  ASSERT_GT(count_pgn(lists, n2k::kPgnPgnList), 2u);
  for (const auto& id : ids_of(lists))
    EXPECT_EQ(id.destination, 0x42);

  ProfileOutput claim;
  p.on_frame(frame(request(n2k::kPgnIsoAddressClaim, 0x42, 255)), t0 + 1s, claim);
  EXPECT_EQ(decoded<n2k::IsoAddressClaim>(claim).size(), 1u);

  ProfileOutput nak;
  p.on_frame(frame(request(129029, 0x42, 35)), t0 + 1s, nak);
  const auto acks = decoded<n2k::IsoAcknowledgement>(nak);
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].message.control, n2k::IsoControl::nak);
  EXPECT_EQ(acks[0].message.pgn, 129029u);
  EXPECT_EQ(acks[0].id.destination, 0x42);

  for (const can_frame& f : {request(129029, 0x42, 255),                         // global: no NAK
                             request(n2k::kPgnProductInformation, 0x42, 36)}) {  // not us
    ProfileOutput none;
    p.on_frame(frame(f), t0 + 1s, none);
    EXPECT_TRUE(none.frames.empty());
  }
}

TEST_F(Nmea2000ProfileTest, StatusAndResultAreBroadcastInProprietaryPgns) {
  Nmea2000Profile p = claimed();
  PublishStatus s;
  s.state = cgw::can::CalibrationState::collecting;
  s.progress_pct = 50.0;
  s.coverage_deg = 180.0;
  s.samples = 90;
  ProfileOutput out;
  p.on_status(s, out);
  ASSERT_EQ(out.frames.size(), 1u);
  const auto d = n2k::decode_proprietary<cgw::can::CalibrationStatusMsg>(out.frames[0].frame);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->message.state, cgw::can::CalibrationState::collecting);
  EXPECT_NEAR(*d->message.coverage_deg, 180.0, 0.05);
  EXPECT_EQ(d->message.samples, 90u);

  cgw::gateway::PublishResult r;
  r.report = cgw::gateway::ResultReport{1.25, -0.5, 0.01, 0.02, cgw::can::Quality::good, true};
  ProfileOutput res;
  p.on_result(r, res);
  ASSERT_EQ(res.frames.size(), 2u);
  const auto a = n2k::decode_calibration_result(res.frames[0].frame);
  const auto b = n2k::decode_calibration_result_sigma(res.frames[1].frame);
  ASSERT_TRUE(a);
  ASSERT_TRUE(b);
  EXPECT_NEAR(*a->message.alpha_deg, 1.25, 1e-3);
  EXPECT_NEAR(*a->message.beta_deg, -0.5, 1e-3);
  EXPECT_NEAR(*b->message.sigma_beta_deg, 0.02, 1e-3);
  EXPECT_TRUE(a->message.active);
}

TEST_F(Nmea2000ProfileTest, TheDefaultUniqueNumberIsStableAndDependsOnTheIdentity) {
  config_.nmea2000.unique_number.reset();
  const auto a = cgw::gateway::profiles::nmea2000_name(config_.nmea2000, "machine-a:/dev/ttyUSB0");
  const auto b = cgw::gateway::profiles::nmea2000_name(config_.nmea2000, "machine-a:/dev/ttyUSB0");
  const auto c = cgw::gateway::profiles::nmea2000_name(config_.nmea2000, "machine-b:/dev/ttyUSB0");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Two lines of one read share its clock reading; each is its own sample (its own SID and value).
TEST_F(Nmea2000ProfileTest, TwoLinesOfOneReadEachGoOutWithTheirHeading) {
  config_.nmea2000.heading_hz = 100.0;
  Nmea2000Profile p = claimed();
  ProfileOutput out;
  CarrierOutputs a = sample(10.0, t0 + 300ms);
  a.sample_number = 7;
  CarrierOutputs b = sample(11.0, t0 + 300ms);
  b.sample_number = 8;
  p.on_sample(a, t0 + 300ms, out);
  p.on_sample(b, t0 + 300ms, out);
  const auto h = decoded<n2k::VesselHeading>(out);
  ASSERT_EQ(h.size(), 2u);
  ASSERT_TRUE(h[0].message.heading_rad && h[1].message.heading_rad);
  EXPECT_NEAR(*h[1].message.heading_rad, 11.0 * M_PI / 180.0, 1e-4);
  EXPECT_NE(h[0].message.sid, h[1].message.sid);
}

}  // namespace

namespace {

// Issue 11, item 1: the budget in front of on_frame needs to know, cheaply, who asked for an
// answer: requests to us or to all, and commands to us; never claims or other traffic.
TEST_F(Nmea2000ProfileTest, ACommandFloodIsBudgetedBySenderAnswerSourceNamesIt) {
  Nmea2000Profile p = claimed();
  EXPECT_EQ(p.answer_source(frame(command(0x22, 35, 6, 1))), 0x22);
  EXPECT_EQ(p.answer_source(frame(request(126996, 0x40, 35))), 0x40);
  EXPECT_EQ(p.answer_source(frame(request(126996, 0x41, 0xFF))), 0x41);
  EXPECT_FALSE(p.answer_source(frame(request(126996, 0x41, 36)))) << "to another node";
  EXPECT_FALSE(p.answer_source(frame(command(0x22, 36, 6, 1)))) << "to another node";
  EXPECT_FALSE(p.answer_source(frame(claim_from(0x50, 1234))));
  Nmea2000Profile unclaimed(config_, context_, t0);
  EXPECT_FALSE(unclaimed.answer_source(frame(command(0x22, 35, 6, 1)))) << "no address yet";
}

}  // namespace

namespace {

// Issue 12: on sample (the NMEA 2000 default) the PGNs of one sample leave with it, sharing its
// SID; without a sample, not-available at the nominal period keeps the node visibly alive.
TEST_F(Nmea2000ProfileTest, SendOnSampleSendsTheSamplesPgnsAtOnceWithOneSid) {
  config_.nmea2000.attitude_hz = 10.0;
  Nmea2000Profile p = claimed();
  ProfileOutput out;
  p.on_sample(sample(10.0, t0 + 300ms), t0 + 300ms, out);
  const auto h = decoded<n2k::VesselHeading>(out);
  const auto a = decoded<n2k::Attitude>(out);
  ASSERT_EQ(h.size(), 1u);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_TRUE(h[0].message.heading_rad);
  EXPECT_NEAR(*h[0].message.heading_rad, 10.0 * M_PI / 180.0, 1e-4);
  ASSERT_TRUE(h[0].message.sid);
  EXPECT_EQ(h[0].message.sid, a[0].message.sid);
  ProfileOutput quiet;
  p.on_tick(snapshot(), t0 + 300ms + 150ms, quiet);
  const auto na = decoded<n2k::VesselHeading>(quiet);
  ASSERT_EQ(na.size(), 1u);
  EXPECT_FALSE(na[0].message.heading_rad);
}

// Issue 15: 127250 has no quality field, so by default (nmea2000.disturbed_heading =
// not-available) a disturbed sample's heading, deviation, the rate of turn and the yaw go as
// "data not available"; pitch, roll, the variation and the measured field stay. The rate starts
// again after the disturbance instead of mixing disturbed headings in.
TEST_F(Nmea2000ProfileTest, ADisturbedHeadingGoesAsNotAvailableByDefault) {
  config_.nmea2000.attitude_hz = 10.0;
  declination_ = 2.0;
  Nmea2000Profile p = claimed();
  const auto send = [&](const CarrierOutputs& o) {
    ProfileOutput out;
    p.on_sample(o, o.sample_time, out);
    return out;
  };
  send(sample(10.0, t0 + 300ms));
  const ProfileOutput before = send(sample(11.0, t0 + 400ms));
  ASSERT_EQ(decoded<n2k::RateOfTurn>(before).size(), 1u);
  EXPECT_NEAR(*decoded<n2k::RateOfTurn>(before)[0].message.rate_rad_s, 10.0 * M_PI / 180.0, 1e-6);

  for (auto t : {t0 + 500ms, t0 + 600ms}) {
    const ProfileOutput out = send(disturbed_sample(40.0, t));
    const auto h = decoded<n2k::VesselHeading>(out);
    ASSERT_EQ(h.size(), 1u);
    EXPECT_FALSE(h[0].message.heading_rad);
    EXPECT_FALSE(h[0].message.deviation_rad);
    EXPECT_TRUE(h[0].message.sid) << "the frame of this sample, without its heading";
    ASSERT_TRUE(h[0].message.variation_rad);
    EXPECT_NEAR(*h[0].message.variation_rad, 2.0 * M_PI / 180.0, 1e-4);
    const auto r = decoded<n2k::RateOfTurn>(out);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_FALSE(r[0].message.rate_rad_s);
    const auto a = decoded<n2k::Attitude>(out);
    ASSERT_EQ(a.size(), 1u);
    EXPECT_FALSE(a[0].message.yaw_rad);
    ASSERT_TRUE(a[0].message.pitch_rad);
    EXPECT_NEAR(*a[0].message.pitch_rad, 2.0 * M_PI / 180.0, 1e-4);
    EXPECT_EQ(count_pgn(out, 65281), 1u) << "the measured field still goes";
  }
  // A stale tick in between repeats nothing: still not available.
  ProfileOutput tick;
  p.on_tick(snapshot(), t0 + 650ms, tick);
  for (const auto& r : decoded<n2k::RateOfTurn>(tick))
    EXPECT_FALSE(r.message.rate_rad_s);

  // Cleared: the heading at once; the rate from two undisturbed samples, not across the gap.
  const ProfileOutput first = send(sample(12.0, t0 + 700ms));
  ASSERT_EQ(decoded<n2k::VesselHeading>(first).size(), 1u);
  EXPECT_NEAR(*decoded<n2k::VesselHeading>(first)[0].message.heading_rad, 12.0 * M_PI / 180.0,
              1e-4);
  ASSERT_EQ(decoded<n2k::RateOfTurn>(first).size(), 1u);
  EXPECT_FALSE(decoded<n2k::RateOfTurn>(first)[0].message.rate_rad_s);
  const ProfileOutput second = send(sample(13.0, t0 + 800ms));
  ASSERT_EQ(decoded<n2k::RateOfTurn>(second).size(), 1u);
  EXPECT_NEAR(*decoded<n2k::RateOfTurn>(second)[0].message.rate_rad_s, 10.0 * M_PI / 180.0, 1e-6);
  ASSERT_EQ(decoded<n2k::Attitude>(second).size(), 1u);
  EXPECT_NEAR(*decoded<n2k::Attitude>(second)[0].message.yaw_rad, 13.0 * M_PI / 180.0, 1e-4);
}

// nmea2000.disturbed_heading = measured: the disturbed heading goes as measured, and so do the
// rate of turn and the yaw computed from it.
TEST_F(Nmea2000ProfileTest, WithMeasuredTheDisturbedHeadingIsSent) {
  config_.nmea2000.attitude_hz = 10.0;
  config_.nmea2000.disturbed_heading = cgw::gateway::DisturbedHeading::measured;
  Nmea2000Profile p = claimed();
  ProfileOutput ignored;
  p.on_sample(disturbed_sample(10.0, t0 + 300ms), t0 + 300ms, ignored);
  ProfileOutput out;
  p.on_sample(disturbed_sample(11.0, t0 + 400ms), t0 + 400ms, out);
  const auto h = decoded<n2k::VesselHeading>(out);
  ASSERT_EQ(h.size(), 1u);
  ASSERT_TRUE(h[0].message.heading_rad);
  EXPECT_NEAR(*h[0].message.heading_rad, 11.0 * M_PI / 180.0, 1e-4);
  const auto r = decoded<n2k::RateOfTurn>(out);
  ASSERT_EQ(r.size(), 1u);
  ASSERT_TRUE(r[0].message.rate_rad_s);
  EXPECT_NEAR(*r[0].message.rate_rad_s, 10.0 * M_PI / 180.0, 1e-6);
  const auto a = decoded<n2k::Attitude>(out);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_TRUE(a[0].message.yaw_rad);
  EXPECT_NEAR(*a[0].message.yaw_rad, 11.0 * M_PI / 180.0, 1e-4);
}

// The fixed schedule (tx_mode schedule) withholds it the same way.
TEST_F(Nmea2000ProfileTest, OnTheScheduleADisturbedHeadingIsWithheldToo) {
  config_.rates.tx_mode = cgw::gateway::TxMode::schedule;
  Nmea2000Profile p = claimed();
  // The 127250 of a tick 100 ms after the sample.
  const auto heading_after = [&](const CarrierOutputs& o) {
    ProfileOutput ignored;
    p.on_sample(o, o.sample_time, ignored);
    ProfileOutput out;
    p.on_tick(snapshot(), o.sample_time + 100ms, out);
    const auto h = decoded<n2k::VesselHeading>(out);
    EXPECT_EQ(h.size(), 1u);
    return h.empty() ? n2k::VesselHeading{} : h[0].message;
  };
  const n2k::VesselHeading disturbed = heading_after(disturbed_sample(10.0, t0 + 300ms));
  EXPECT_TRUE(disturbed.sid);
  EXPECT_FALSE(disturbed.heading_rad);
  const n2k::VesselHeading after = heading_after(sample(11.0, t0 + 450ms));
  ASSERT_TRUE(after.heading_rad);
  EXPECT_NEAR(*after.heading_rad, 11.0 * M_PI / 180.0, 1e-4);
}

}  // namespace

}  // namespace nmea2000_profile_test
