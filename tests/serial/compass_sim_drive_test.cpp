// compass-sim's road-driving script commands (issue 15): drive, remount, disturb, and their
// effect on the physics and the truth CSV.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/support/test_paths.hpp"
#include "tools/compass-sim/motion_script.hpp"
#include "tools/compass-sim/sensor_model.hpp"
#include "tools/compass-sim/truth_writer.hpp"

namespace cgw::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct DriveStats {
  double duration_s = 0.0;
  double turning_deg = 0.0;  // sum of |heading change|
  double max_abs_pitch = 0.0, max_abs_roll = 0.0;
  double mean_pitch = 0.0, mean_roll = 0.0;
  int turns = 0;  // runs of samples turning faster than 3 deg/s
};

DriveStats stats(const MotionScript& s, double dt = 0.125) {
  DriveStats st;
  st.duration_s = s.duration_s();
  double prev = s.at(0.0).rotation_deg;
  bool turning = false;
  int n = 0;
  for (double t = dt; t < s.duration_s(); t += dt, ++n) {
    const CarrierPose p = s.at(t);
    const double d = p.rotation_deg - prev;
    prev = p.rotation_deg;
    st.turning_deg += std::abs(d);
    const bool now = std::abs(d) / dt > 3.0;
    if (now && !turning) ++st.turns;
    turning = now;
    st.max_abs_pitch = std::max(st.max_abs_pitch, std::abs(p.plane_pitch_deg));
    st.max_abs_roll = std::max(st.max_abs_roll, std::abs(p.plane_roll_deg));
    st.mean_pitch += p.plane_pitch_deg;
    st.mean_roll += p.plane_roll_deg;
  }
  st.mean_pitch /= n;
  st.mean_roll /= n;
  return st;
}

TEST(DriveScript, ThirtyMinutesOfTurnsStraightsGradesAndBanking) {
  const MotionScript s = MotionScript::parse("drive 30 7");
  const DriveStats st = stats(s);
  EXPECT_DOUBLE_EQ(st.duration_s, 1800.0);
  // Legs of 10-60 s and turns of 20-180 deg at 5-25 deg/s: some 40-80 turns in 30 min.
  EXPECT_GT(st.turns, 30);
  EXPECT_LT(st.turns, 120);
  EXPECT_GT(st.turning_deg, 30.0 * 20.0);
  // Grades within 6 deg and banking within 4 deg, plus under 0.3 deg of vibration.
  EXPECT_LE(st.max_abs_pitch, 6.31);
  EXPECT_LE(st.max_abs_roll, 4.31);
  EXPECT_GT(st.max_abs_pitch, 1.0);  // roads are not all flat
  EXPECT_LT(std::abs(st.mean_pitch), 1.0);
  EXPECT_LT(std::abs(st.mean_roll), 1.0);
}

TEST(DriveScript, TheSeedFixesTheRoadAndAnotherSeedChangesIt) {
  const MotionScript a = MotionScript::parse("drive 5 3");
  const MotionScript b = MotionScript::parse("drive 5 3");
  const MotionScript c = MotionScript::parse("drive 5 4");
  int differ = 0;
  for (double t = 0.0; t < 300.0; t += 1.0) {
    EXPECT_EQ(a.at(t).rotation_deg, b.at(t).rotation_deg);
    EXPECT_EQ(a.at(t).plane_pitch_deg, b.at(t).plane_pitch_deg);
    if (std::abs(a.at(t).rotation_deg - c.at(t).rotation_deg) > 1.0) ++differ;
  }
  EXPECT_GT(differ, 100);
}

TEST(DriveScript, VibrationShakesTheTiltByTenthsOfADegree) {
  const MotionScript s = MotionScript::parse("drive 1 2");
  double lo = 1e9, hi = -1e9;
  // Inside one straight leg (the first 10 s at least) only the vibration moves the pitch.
  for (double t = 0.0; t < 9.0; t += 0.01) {
    lo = std::min(lo, s.at(t).plane_pitch_deg);
    hi = std::max(hi, s.at(t).plane_pitch_deg);
  }
  EXPECT_GT(hi - lo, 0.1);
  EXPECT_LT(hi - lo, 0.61);
}

TEST(DriveScript, TheTiltBeforeTheDriveIsRestoredAfterIt) {
  const MotionScript s = MotionScript::parse("tilt 2 1; drive 1; wait 5");
  EXPECT_DOUBLE_EQ(s.at(62.0).plane_pitch_deg, 2.0);
  EXPECT_DOUBLE_EQ(s.at(62.0).plane_roll_deg, 1.0);
}

TEST(DriveScript, RemountTakesEffectAtItsMomentInTheScript) {
  const MotionScript s = MotionScript::parse("drive 2; remount 1.5 -2; drive 1 9; remount 0 0");
  EXPECT_EQ(s.mount_at(119.9), nullptr);
  ASSERT_NE(s.mount_at(120.0), nullptr);
  EXPECT_DOUBLE_EQ(s.mount_at(150.0)->alpha_deg, 1.5);
  EXPECT_DOUBLE_EQ(s.mount_at(150.0)->beta_deg, -2.0);
  EXPECT_DOUBLE_EQ(s.mount_at(181.0)->alpha_deg, 0.0);

  SensorModel m({25.0, 40.0, 0.0}, {}, {}, 1);
  const CarrierPose level{30.0, 0.0, 0.0};
  const TruthState before = m.truth(level);
  m.set_tilt_misalignment({1.5 * kDeg, -2.0 * kDeg});
  const TruthState after = m.truth(level);
  EXPECT_DOUBLE_EQ(after.alpha_deg, 1.5);
  EXPECT_DOUBLE_EQ(after.beta_deg, -2.0);
  const Eigen::Vector3d n = calib::body_z_in_sensor({1.5 * kDeg, -2.0 * kDeg});
  EXPECT_NEAR(n.dot(after.field_sensor_uT), 40.0, 1e-9);  // level: n . m_s = V
  EXPECT_NEAR(before.field_body_uT.x(), after.field_body_uT.x(), 1e-12);
}

TEST(DisturbScript, AddsTheFieldInItsDirectionForItsDuration) {
  const MotionScript s = MotionScript::parse("wait 10; disturb 5 3; wait 10; disturb 2 1 0 0");
  EXPECT_EQ(s.disturbance_nav_uT(9.99).norm(), 0.0);
  const Eigen::Vector3d d = s.disturbance_nav_uT(10.0);
  EXPECT_NEAR(d.norm(), 5.0, 1e-12);
  EXPECT_NEAR(d.x(), 0.0, 1e-12);                          // azimuth 90: east
  EXPECT_NEAR(d.z(), 5.0 * std::sin(60.0 * kDeg), 1e-12);  // dip 60
  EXPECT_EQ(s.disturbance_nav_uT(13.0).norm(), 0.0);
  EXPECT_NEAR(s.disturbance_nav_uT(10.0).norm(), 5.0, 1e-12);
  // "disturb" takes no time: the second starts at 10 + 10.
  EXPECT_NEAR(s.disturbance_nav_uT(20.5).x(), 2.0, 1e-12);
  EXPECT_EQ(s.disturbance_nav_uT(21.0).norm(), 0.0);

  SensorModel m({25.0, 40.0, 0.0}, {}, {}, 1);
  const TruthState t = m.truth({0.0, 0.0, 0.0}, d);
  EXPECT_NEAR(t.disturbance_uT, 5.0, 1e-12);
  EXPECT_NEAR(t.field_body_uT.y(), 25.0 * 0.0 + d.y(), 1e-9);  // heading 0: east is body y
}

TEST(DriveScript, BadArgumentsThrow) {
  for (const char* bad :
       {"drive", "drive 1 2 3", "drive -1", "drive 1441", "drive 1 2.5", "remount 1",
        "remount 95 0", "disturb 5", "disturb 5 -1", "disturb 5 1 90"}) {
    EXPECT_THROW(MotionScript::parse(bad), std::invalid_argument) << bad;
  }
}

TEST(TruthCsv, RecordsTheMountingAndTheDisturbance) {
  const std::string path = cgw::test::binary_dir() + "/compass_sim_drive_truth.csv";
  {
    TruthWriter w(path);
    TruthState t;
    t.alpha_deg = 1.25;
    t.beta_deg = -2.5;
    t.disturbance_uT = 5.0;
    w.row(1.0, "M", t, "line");
  }
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_NE(header.find("alpha_deg,beta_deg,disturbance_uT,line"), std::string::npos);
  EXPECT_NE(row.find(",1.250000,-2.500000,5.000000,\"line\""), std::string::npos) << row;
}

}  // namespace
}  // namespace cgw::sim
