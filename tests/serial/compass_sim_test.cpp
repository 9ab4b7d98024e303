// compass-sim's pure parts: the motion script, the physics against docs/conventions.md, the
// device emulation, the line formats (parsed back by the gateway's own parsers) and the faults.
#include <cmath>
#include <numbers>
#include <string>
#include <variant>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "calib/misalignment.hpp"
#include "gateway/serial/nmea_checksum.hpp"
#include "gateway/serial/protocol.hpp"
#include "tools/compass-sim/device_emulator.hpp"
#include "tools/compass-sim/fault_injector.hpp"
#include "tools/compass-sim/motion_script.hpp"
#include "tools/compass-sim/sensor_model.hpp"
#include "tools/compass-sim/sentence_format.hpp"

namespace cgw::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// ---- motion script -----------------------------------------------------------------------------

TEST(MotionScript, TheIssuesExample) {
  const MotionScript s = MotionScript::parse("hold 30 2; rotate 360 36; hold 0 5");
  EXPECT_DOUBLE_EQ(s.duration_s(), 43.0);
  EXPECT_DOUBLE_EQ(s.at(0.0).rotation_deg, 30.0);
  EXPECT_DOUBLE_EQ(s.at(1.99).rotation_deg, 30.0);
  EXPECT_DOUBLE_EQ(s.at(2.0).rotation_deg, 30.0);
  EXPECT_DOUBLE_EQ(s.at(20.0).rotation_deg, 210.0);
  EXPECT_NEAR(s.at(37.999).rotation_deg, 389.99, 1e-9);
  EXPECT_DOUBLE_EQ(s.at(38.0).rotation_deg, 0.0);
  EXPECT_DOUBLE_EQ(s.at(1000.0).rotation_deg, 0.0);  // keeps the final pose
}

TEST(MotionScript, TiltWaitAndNegativeRotation) {
  const MotionScript s = MotionScript::parse("tilt 10 -5\nwait 1; rotate -90 3", {45.0, 0, 0});
  EXPECT_DOUBLE_EQ(s.at(0.5).rotation_deg, 45.0);
  EXPECT_DOUBLE_EQ(s.at(0.5).plane_pitch_deg, 10.0);
  EXPECT_DOUBLE_EQ(s.at(0.5).plane_roll_deg, -5.0);
  EXPECT_DOUBLE_EQ(s.at(2.5).rotation_deg, 0.0);
  EXPECT_DOUBLE_EQ(s.at(9.0).rotation_deg, -45.0);
}

TEST(MotionScript, BadScriptsThrowWithTheCommand) {
  for (const char* bad :
       {"spin 3 4", "hold 30", "rotate 1 2 3", "hold x 2", "wait -1", "tilt 95 0"}) {
    EXPECT_THROW(MotionScript::parse(bad), std::invalid_argument) << bad;
  }
  EXPECT_NO_THROW(MotionScript::parse(" ; ;hold 1 1;"));
}

// ---- physics
// --------------------------------------------------------------------------------------

SensorModel model(Mounting m = {}, SensorErrors e = {}, EarthField f = {25.0, 40.0, 0.0}) {
  return SensorModel(f, m, e, 7);
}

TEST(SensorModel, LevelBodyMeasuresTheConventionsField) {
  SensorModel sm = model();
  for (double psi : {0.0, 30.0, 90.0, 200.0, 359.0}) {
    const TruthState t = sm.truth({psi, 0.0, 0.0});
    // docs/conventions.md: m_b = (H cos psi, -H sin psi, V).
    EXPECT_NEAR(t.field_body_uT.x(), 25.0 * std::cos(psi * kDeg), 1e-12);
    EXPECT_NEAR(t.field_body_uT.y(), -25.0 * std::sin(psi * kDeg), 1e-12);
    EXPECT_NEAR(t.field_body_uT.z(), 40.0, 1e-12);
    EXPECT_NEAR(t.heading_true_deg, psi, 1e-9);
    EXPECT_NEAR(t.pitch_deg, 0.0, 1e-12);
    const DeviceReading r = sm.read(t);
    EXPECT_NEAR(r.heading_magnetic_deg, psi, 1e-9);
    EXPECT_NEAR(r.pitch_deg, 0.0, 1e-12);
    EXPECT_NEAR(r.roll_deg, 0.0, 1e-12);
    EXPECT_NEAR((r.accel_sensor_g - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  }
}

TEST(SensorModel, MisalignmentFollowsTheCalibModel) {
  const calib::Misalignment m{3.0 * kDeg, -2.0 * kDeg};
  SensorModel sm = model({m, 0.0});
  const TruthState t = sm.truth({123.0, 0.0, 0.0});
  EXPECT_LT((t.field_sensor_uT - calib::to_sensor_frame(m, t.field_body_uT)).norm(), 1e-12);
  // Level carrier: the sensor's accelerometer sees body z tilted by the mounting, so the device
  // reports pitch -alpha (sensor x tilted towards body z, i.e. nose down) and roll beta.
  const DeviceReading r = sm.read(t);
  EXPECT_NEAR(r.pitch_deg, -3.0, 1e-9);
  EXPECT_NEAR(r.roll_deg, -2.0, 1e-9);
  // The device's tilt-compensated heading is that of its own frame: a pure tilt of the mounting
  // changes it only slightly, a yaw offset shifts it one for one.
  EXPECT_NEAR(r.heading_magnetic_deg, 123.0, 0.5);
  SensorModel yawed = model({m, 5.0 * kDeg});
  EXPECT_NEAR(yawed.read(yawed.truth({123.0, 0, 0})).heading_magnetic_deg, 128.0, 0.5);
}

TEST(SensorModel, SwingStaysOnThePlaneOfBodyZ) {
  // conventions.md: during a rotation about body z every m_s lies on n . m_s = V with
  // n = M e_z, whatever the tilt of the rotation plane.
  const calib::Misalignment m{4.0 * kDeg, 7.0 * kDeg};
  SensorModel sm = model({m, 0.0}, {}, {20.0, 45.0, 8.0});
  const Eigen::Vector3d n = calib::sensor_from_body(m).col(2);
  const double plane = n.dot(sm.truth({0.0, 25.0, -10.0}).field_sensor_uT);
  for (double psi = 0.0; psi < 360.0; psi += 7.5) {
    EXPECT_NEAR(n.dot(sm.truth({psi, 25.0, -10.0}).field_sensor_uT), plane, 1e-9);
  }
}

TEST(SensorModel, TiltedPlaneAndDeviceTiltCompensation) {
  SensorModel sm = model({}, {}, {25.0, 40.0, 10.0});
  const TruthState t0 = sm.truth({0.0, 20.0, -8.0});
  EXPECT_NEAR(t0.pitch_deg, 20.0, 1e-9);
  EXPECT_NEAR(t0.roll_deg, -8.0, 1e-9);
  for (double psi : {0.0, 45.0, 170.0, 300.0}) {
    const TruthState t = sm.truth({psi, 20.0, -8.0});
    const DeviceReading r = sm.read(t);
    EXPECT_NEAR(r.pitch_deg, t.pitch_deg, 1e-9);
    EXPECT_NEAR(r.roll_deg, t.roll_deg, 1e-9);
    // Aligned, no iron: the tilt-compensated magnetic heading is the true heading minus the
    // declination.
    EXPECT_NEAR(std::remainder(r.heading_magnetic_deg - (t.heading_true_deg - 10.0), 360.0), 0.0,
                1e-9);
  }
}

TEST(SensorModel, HardAndSoftIronInTheSensorFrame) {
  SensorErrors e;
  e.hard_iron_uT = Eigen::Vector3d(3.0, -2.0, 1.0);
  e.soft_iron << 1.05, 0.01, 0, 0.01, 0.97, 0, 0, 0, 1.0;
  SensorModel sm = model({}, e);
  const TruthState t = sm.truth({60.0, 0.0, 0.0});
  EXPECT_LT((t.field_sensor_uT - (e.soft_iron * t.field_body_uT + e.hard_iron_uT)).norm(), 1e-12);
}

TEST(SensorModel, NoiseIsSeededAndHasTheRequestedSigma) {
  SensorErrors e;
  e.field_noise_uT = 0.5;
  e.angle_noise_deg = 0.2;
  SensorModel a({}, {}, e, 99), b({}, {}, e, 99), c({}, {}, e, 100);
  const TruthState t = a.truth({10.0, 0, 0});
  EXPECT_EQ(a.read(t).field_sensor_uT, b.read(t).field_sensor_uT);
  EXPECT_NE(a.read(t).field_sensor_uT, c.read(t).field_sensor_uT);
  double sum2 = 0.0, pitch2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const DeviceReading r = a.read(t);
    sum2 += (r.field_sensor_uT - t.field_sensor_uT).squaredNorm();
    pitch2 += r.pitch_deg * r.pitch_deg;
  }
  EXPECT_NEAR(std::sqrt(sum2 / (3.0 * n)), 0.5, 0.02);
  EXPECT_NEAR(std::sqrt(pitch2 / n), 0.2, 0.01);
}

// ---- formats, parsed back by the gateway's parsers ---------------------------------------------

DeviceReading reading() {
  DeviceReading r;
  r.field_sensor_uT = Eigen::Vector3d(21.37, -12.04, 43.96);
  r.heading_magnetic_deg = 29.44;
  r.pitch_deg = 2.66;
  r.roll_deg = -1.04;
  const double p = r.pitch_deg * kDeg, q = r.roll_deg * kDeg;
  r.accel_sensor_g =
      Eigen::Vector3d(std::sin(p), -std::cos(p) * std::sin(q), -std::cos(p) * std::cos(q));
  return r;
}

serial::CompassSample parse_back(serial::Protocol p, const std::string& line) {
  serial::ParserConfig c;
  c.protocol = p;
  const serial::ParseResult r = serial::parse_line(c, line, {});
  EXPECT_TRUE(std::holds_alternative<serial::CompassSample>(r)) << line;
  return std::holds_alternative<serial::CompassSample>(r) ? std::get<serial::CompassSample>(r)
                                                          : serial::CompassSample{};
}

TEST(SentenceFormat, Hmr3300LinesLikeTheDatasheet) {
  const FormatOptions o;
  EXPECT_EQ(format_sentence(Sentence::hmr_heading, reading(), o), "29.4, 2.7, -1.0");
  FormatOptions rp;
  rp.tilt_order = serial::TiltOrder::roll_pitch;
  EXPECT_EQ(format_sentence(Sentence::hmr_heading, reading(), rp), "29.4, -1.0, 2.7");
  // 150 counts per uT by default.
  EXPECT_EQ(format_sentence(Sentence::hmr_field, reading(), o), "3206, -1806, 6594");
  DeviceReading north = reading();
  north.heading_magnetic_deg = 359.96;
  north.roll_deg = -0.04;
  EXPECT_EQ(format_sentence(Sentence::hmr_heading, north, o), "0.0, 2.7, 0.0");
}

TEST(SentenceFormat, EveryLineParsesBackWithinItsQuantisation) {
  const DeviceReading r = reading();
  FormatOptions o;
  o.variation_deg = -3.5;
  const struct {
    serial::Protocol protocol;
    Sentence sentence;
    double field_step_uT;
  } cases[] = {
      {serial::Protocol::hmr3300, Sentence::hmr_heading, 0},
      {serial::Protocol::hmr3300, Sentence::hmr_field, 1.0 / 150.0},
      {serial::Protocol::hmr3000, Sentence::hpr, 0},
      {serial::Protocol::hmr3000, Sentence::hdg, 0},
      {serial::Protocol::hmr3000, Sentence::hdt, 0},
      {serial::Protocol::hmr3000, Sentence::xdr, 0.01},
      {serial::Protocol::hmr3000, Sentence::ccd, 0.1},
      {serial::Protocol::nmea, Sentence::hdm, 0},
      {serial::Protocol::os5000, Sentence::os5000, 0.001},
  };
  for (const auto& c : cases) {
    const std::string line = format_sentence(c.sentence, r, o);
    SCOPED_TRACE(line);
    if (line.front() == '$') {
      EXPECT_EQ(serial::unframe_sentence(line).status, serial::ChecksumStatus::valid);
    }
    const serial::CompassSample s = parse_back(c.protocol, line);
    if (s.heading_sensor_deg) {
      const double expect =
          c.sentence == Sentence::hdt ? r.heading_magnetic_deg - 3.5 : r.heading_magnetic_deg;
      EXPECT_NEAR(*s.heading_sensor_deg, expect, 0.05 + 1e-9);
    }
    if (s.pitch_sensor_deg) {
      EXPECT_NEAR(*s.pitch_sensor_deg, r.pitch_deg, 0.05 + 1e-6);
    }
    if (s.roll_sensor_deg) {
      EXPECT_NEAR(*s.roll_sensor_deg, r.roll_deg, 0.05 + 1e-6);
    }
    if (c.field_step_uT > 0) {
      ASSERT_TRUE(s.field_sensor_uT);
      EXPECT_LE((*s.field_sensor_uT - r.field_sensor_uT).cwiseAbs().maxCoeff(),
                c.field_step_uT / 2 + 1e-9);
    }
  }
}

TEST(SentenceFormat, Hmr3000AlarmsNullTheValue) {
  FormatOptions o;
  o.field_alarm_high_uT = 40.0;  // |B| is 50 uT: high alarm
  o.tilt_alarm_deg = 2.0;        // pitch 2.66: alarm, roll 1.04: fine
  const std::string line = format_sentence(Sentence::hpr, reading(), o);
  EXPECT_EQ(line.substr(0, line.find('*')), "$PTNTHPR,,P,,P,-1.0,N");
  const serial::CompassSample s = parse_back(serial::Protocol::hmr3000, line);
  EXPECT_FALSE(s.heading_sensor_deg);
  EXPECT_TRUE(serial::has(s.status, serial::DeviceStatus::heading_alarm));
  EXPECT_TRUE(serial::has(s.status, serial::DeviceStatus::pitch_alarm));
}

TEST(SentenceFormat, FixedNeverPrintsMinusZero) {
  EXPECT_EQ(fixed(-0.04, 1), "0.0");
  EXPECT_EQ(fixed(-0.05, 1), "-0.1");
  EXPECT_EQ(fixed(12.345, 2), "12.35");
  EXPECT_DOUBLE_EQ(heading_tenths(359.97), 0.0);
}

// ---- device emulation -------------------------------------------------------------------------

TEST(DeviceEmulator, Hmr3300ModesNeedTheStopCondition) {
  DeviceEmulator d(serial::Protocol::hmr3300, HmrMode::heading, {});
  EXPECT_EQ(d.streaming_sentences(), std::vector<Sentence>{Sentence::hmr_heading});
  CommandResult r = d.handle_command("*M");  // while streaming: ignored
  EXPECT_TRUE(r.replies.empty());
  EXPECT_EQ(d.mode(), HmrMode::heading);
  r = d.handle_command("*Q");
  EXPECT_TRUE(r.answer.empty());
  d.handle_command("*S");
  EXPECT_TRUE(d.streaming_sentences().empty());
  r = d.handle_command("*Q");
  EXPECT_EQ(r.answer, std::vector<Sentence>{Sentence::hmr_heading});
  d.handle_command("*M");
  EXPECT_EQ(d.mode(), HmrMode::magnetometer);
  EXPECT_EQ(d.nvm_writes(), 1u);
  d.handle_command("*S");
  EXPECT_EQ(d.streaming_sentences(), std::vector<Sentence>{Sentence::hmr_field});
  EXPECT_EQ(d.handle_command("*X").replies, std::vector<std::string>{"#I"});
  EXPECT_EQ(d.handle_command("*L").replies, std::vector<std::string>{"#I"});  // HMR3200 only
  EXPECT_EQ(d.handle_command("  ").replies.size(), 0u);
}

TEST(DeviceEmulator, Hmr3000AcksValidCommandsAndAnswersQueries) {
  DeviceEmulator d(serial::Protocol::hmr3000, HmrMode::heading,
                   default_sentences(serial::Protocol::hmr3000));
  EXPECT_EQ(d.streaming_sentences().size(), 4u);
  EXPECT_EQ(d.handle_command(serial::nmea_frame('#', "FA0.3=0")).replies,
            std::vector<std::string>{"#!0000*21"});
  EXPECT_TRUE(d.streaming_sentences().empty());
  EXPECT_TRUE(d.handle_command("#FA0.3=1*00").replies.empty()) << "bad checksum: ignored";
  EXPECT_TRUE(d.streaming_sentences().empty());
  EXPECT_EQ(d.handle_command("$PTNT,HPR*78").answer, std::vector<Sentence>{Sentence::hpr});
  EXPECT_EQ(d.handle_command("$TNHCQ,HDG*27").answer, std::vector<Sentence>{Sentence::hdg});
  d.handle_command("#FA0.3=1*26");
  EXPECT_EQ(d.streaming_sentences().size(), 4u);
}

// ---- faults
// --------------------------------------------------------------------------------------

TEST(FaultInjector, CorruptedChecksumsAreAlwaysWrongAndWellFormed) {
  FaultOptions o;
  o.bad_checksum_probability = 1.0;
  FaultInjector f(o, 3);
  for (int i = 0; i < 200; ++i) {
    std::string line = format_sentence(Sentence::xdr, reading(), {});
    ASSERT_TRUE(f.corrupt_checksum(line));
    EXPECT_EQ(serial::unframe_sentence(line).status, serial::ChecksumStatus::mismatch) << line;
  }
  std::string hmr = "1, 2, 3";
  EXPECT_FALSE(f.corrupt_checksum(hmr));
}

TEST(FaultInjector, GarbageRateDropsAndDropouts) {
  FaultOptions o;
  o.garbage_bytes_per_s = 500.0;
  o.drop_probability = 0.25;
  o.dropouts = {{2.0, 1.5}};
  FaultInjector f(o, 5);
  std::size_t bytes = 0;
  int drops = 0;
  for (int i = 0; i < 1000; ++i) {  // 10 s at 100 Hz
    const std::string g = f.garbage(0.01);
    if (!g.empty()) {
      EXPECT_EQ(g.substr(g.size() - 2), "\r\n");
      bytes += g.size() - 2;
    }
    drops += f.drop_line() ? 1 : 0;
  }
  EXPECT_EQ(bytes, 5000u);
  EXPECT_NEAR(drops, 250, 60);
  EXPECT_FALSE(f.in_dropout(1.99));
  EXPECT_TRUE(f.in_dropout(2.0));
  EXPECT_TRUE(f.in_dropout(3.49));
  EXPECT_FALSE(f.in_dropout(3.5));
}

}  // namespace
}  // namespace cgw::sim
