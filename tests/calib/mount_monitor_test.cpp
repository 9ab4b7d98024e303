// The mount monitor (calib/mount_monitor.hpp) on compass-sim drives played in-process: Unknown
// until enough turning, Consistent on an unchanged mount, ShiftSuspected after a remount with
// the new angles inside the reported sigma, with and without the device's tilt; the tilt-based
// estimate and its disagreement flag; the CUSUM's false-alarm arithmetic.
#include "calib/mount_monitor.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "calib/units.hpp"
#include "tests/calib/drive_feed.hpp"

namespace cgw::calib {
namespace {

using test::DriveSetup;

struct Outcome {
  MountMonitorStatus status;
  bool ever_suspected = false;
  double first_suspected_s = -1.0;
};

Outcome run(const DriveSetup& setup, const std::string& script, bool with_tilt,
            MountMonitorSettings settings = {}) {
  sim::SensorModel model = test::make_model(setup);
  MountMonitor monitor(settings, test::calibrate(model, setup.rate_hz));
  Outcome o;
  test::play(sim::MotionScript::parse(script), model, setup.rate_hz,
             [&](double t, const sim::TruthState&, const sim::DeviceReading& r) {
               monitor.add(t, r.field_sensor_uT, with_tilt ? test::tilt_of(r) : SensorTilt{});
               if (monitor.status().state == MountState::shift_suspected && !o.ever_suspected) {
                 o.ever_suspected = true;
                 o.first_suspected_s = t;
               }
             });
  o.status = monitor.status();
  return o;
}

void print(const char* label, const MountMonitorStatus& s) {
  std::printf("%s: state %d blocks %zu turning %.0f deg", label, static_cast<int>(s.state),
              s.magnetic ? s.magnetic->blocks : 0u, s.window_turning_deg);
  if (s.magnetic) {
    std::printf(" alpha %.3f+-%.3f beta %.3f+-%.3f", rad_to_deg(s.magnetic->misalignment.alpha_rad),
                rad_to_deg(s.magnetic->sigma_alpha_rad),
                rad_to_deg(s.magnetic->misalignment.beta_rad),
                rad_to_deg(s.magnetic->sigma_beta_rad));
  }
  if (s.tilt) {
    std::printf(" tilt alpha %.3f+-%.3f beta %.3f+-%.3f",
                rad_to_deg(s.tilt->misalignment.alpha_rad), rad_to_deg(s.tilt->sigma_alpha_rad),
                rad_to_deg(s.tilt->misalignment.beta_rad), rad_to_deg(s.tilt->sigma_beta_rad));
  }
  std::printf(" cusum %.2f %.2f\n", s.cusum_alpha, s.cusum_beta);
}

TEST(MountMonitor, UnknownUntilEnoughTurningAndWhileDrivingStraight) {
  DriveSetup d;
  const Outcome straight = run(d, "hold 0 600", true);
  EXPECT_EQ(straight.status.state, MountState::unknown);
  EXPECT_EQ(straight.status.counters.turning, 0u);
  EXPECT_FALSE(straight.status.magnetic.has_value());
  // Three minutes of driving: some turning, not yet min_blocks * 360 degrees of it.
  const Outcome short_drive = run(d, "drive 2 5", true);
  EXPECT_EQ(short_drive.status.state, MountState::unknown);
  EXPECT_GT(short_drive.status.counters.accepted, 0u);
}

TEST(MountMonitor, ConsistentOnAnUnchangedMountWithTheAnglesInsideSigma) {
  for (bool with_tilt : {true, false}) {
    DriveSetup d;
    d.seed = 3;
    const Outcome o = run(d, "drive 30 3", with_tilt);
    print(with_tilt ? "unchanged, tilt" : "unchanged, no tilt", o.status);
    EXPECT_EQ(o.status.state, MountState::consistent) << with_tilt;
    EXPECT_FALSE(o.ever_suspected);
    ASSERT_TRUE(o.status.magnetic);
    const MountEstimate& m = *o.status.magnetic;
    EXPECT_NEAR(rad_to_deg(m.misalignment.alpha_rad), d.alpha_deg,
                3.0 * rad_to_deg(m.sigma_alpha_rad));
    EXPECT_NEAR(rad_to_deg(m.misalignment.beta_rad), d.beta_deg,
                3.0 * rad_to_deg(m.sigma_beta_rad));
    EXPECT_GE(o.status.magnetic->blocks, MountMonitorSettings{}.min_blocks);
  }
}

TEST(MountMonitor, RemountOfTwoDegreesIsSuspectedWithTheNewAnglesInsideSigma) {
  for (bool with_tilt : {true, false}) {
    DriveSetup d;
    d.seed = 4;
    const Outcome o = run(d, "drive 10 4; remount 2.4 -1.7; drive 30 5", with_tilt);
    print(with_tilt ? "remount, tilt" : "remount, no tilt", o.status);
    EXPECT_EQ(o.status.state, MountState::shift_suspected) << with_tilt;
    EXPECT_GT(o.first_suspected_s, 600.0);
    ASSERT_TRUE(o.status.magnetic);
    const MountEstimate& m = *o.status.magnetic;
    EXPECT_NEAR(rad_to_deg(m.misalignment.alpha_rad), 2.4, 3.0 * rad_to_deg(m.sigma_alpha_rad));
    EXPECT_NEAR(rad_to_deg(m.misalignment.beta_rad), -1.7, 3.0 * rad_to_deg(m.sigma_beta_rad));
    EXPECT_LT(rad_to_deg(m.sigma_alpha_rad), 0.5);
  }
}

TEST(MountMonitor, TiltEstimateFollowsTheMountAndDisagreesWithAMisalignedAccelerometer) {
  DriveSetup d;
  d.seed = 6;
  const Outcome o = run(d, "drive 30 6", true);
  ASSERT_TRUE(o.status.tilt);
  const MountEstimate& t = *o.status.tilt;
  // Roads average level: the mean measured down is body z, within its sigma (a few tenths of a
  // degree after 30 min of roads with 2 deg grades).
  EXPECT_LT(rad_to_deg(t.sigma_alpha_rad), 0.5);
  EXPECT_NEAR(rad_to_deg(t.misalignment.alpha_rad), d.alpha_deg,
              3.0 * rad_to_deg(t.sigma_alpha_rad));
  EXPECT_NEAR(rad_to_deg(t.misalignment.beta_rad), d.beta_deg, 3.0 * rad_to_deg(t.sigma_beta_rad));
  EXPECT_FALSE(o.status.estimates_disagree);

  // An accelerometer mounted 3 deg off the magnetometer: the two estimates part (the tilt
  // estimate's sigma after 30 min of 2-deg grades is some 0.3-0.5 deg, so 2 deg is marginal).
  sim::SensorModel model = test::make_model(d);
  MountMonitor monitor({}, test::calibrate(model, d.rate_hz));
  const Eigen::Matrix3d accel_off = rotation_y(deg_to_rad(3.0));
  test::play(sim::MotionScript::parse("drive 30 6"), model, d.rate_hz,
             [&](double t_s, const sim::TruthState&, const sim::DeviceReading& r) {
               SensorTilt tilt;
               tilt.accel_sensor = accel_off * r.accel_sensor_g;
               monitor.add(t_s, r.field_sensor_uT, tilt);
             });
  print("accelerometer 3 deg off", monitor.status());
  EXPECT_TRUE(monitor.status().estimates_disagree);
  EXPECT_EQ(monitor.status().state, MountState::consistent);
}

TEST(MountMonitor, ANewReferenceStartsAgain) {
  DriveSetup d;
  sim::SensorModel model = test::make_model(d);
  const CalibrationReference ref = test::calibrate(model, d.rate_hz);
  MountMonitor monitor({}, ref);
  test::play(sim::MotionScript::parse("drive 20 8"), model, d.rate_hz,
             [&](double t, const sim::TruthState&, const sim::DeviceReading& r) {
               monitor.add(t, r.field_sensor_uT, test::tilt_of(r));
             });
  EXPECT_NE(monitor.status().state, MountState::unknown);
  monitor.set_reference(ref);
  EXPECT_EQ(monitor.status().state, MountState::unknown);
  EXPECT_EQ(monitor.status().counters.samples, 0u);
  EXPECT_FALSE(monitor.status().magnetic);
}

TEST(MountMonitor, TurnRateGateCountsOnlyTurningSamples) {
  DriveSetup d;
  d.field_noise_uT = 0.0;
  d.angle_noise_deg = 0.0;
  sim::SensorModel model = test::make_model(d);
  MountMonitor monitor({}, test::calibrate(model, d.rate_hz));
  // 10 s still, 38 s turning at 10 deg/s, 10 s still; 8 Hz.
  test::play(sim::MotionScript::parse("hold 0 10; rotate 380 38; hold 0 10"), model, d.rate_hz,
             [&](double t, const sim::TruthState&, const sim::DeviceReading& r) {
               monitor.add(t, r.field_sensor_uT, test::tilt_of(r));
             });
  // Less a baseline (1 s) at each end: a sample needs turning on both sides of it.
  EXPECT_NEAR(static_cast<double>(monitor.status().counters.turning), 36.0 * 8.0, 10.0);
  EXPECT_EQ(monitor.status().counters.blocks, 1u);  // 360 deg of turning: one block
}

TEST(Cusum, SiegmundArlAndTheRecursion) {
  const CusumSettings s{0.5, 10.0};
  // (exp(2 k b) - 2 k b - 1) / (2 k^2), b = h + 1.166.
  const double b = 11.166;
  EXPECT_NEAR(cusum_one_sided_arl(s, 0.0), (std::exp(b) - b - 1.0) / 0.5, 1e-6);
  EXPECT_NEAR(cusum_false_alarm_arl(s, 2), cusum_one_sided_arl(s, 0.0) / 4.0, 1e-6);
  // A 2-sigma shift is found in about (h + 1.166) / (2 - k) observations.
  EXPECT_NEAR(cusum_one_sided_arl(s, 2.0), b / 1.5, 1.0);
  TwoSidedCusum c(s);
  for (int i = 0; i < 6; ++i)
    EXPECT_FALSE(c.add(2.0));
  EXPECT_TRUE(c.add(2.0));  // 7 * 1.5 = 10.5 > 10
  c.reset();
  for (int i = 0; i < 100; ++i)
    EXPECT_FALSE(c.add(i % 2 == 0 ? 0.4 : -0.4));
}

}  // namespace
}  // namespace cgw::calib
