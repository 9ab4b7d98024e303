// The gateway's integrity stage (gateway/pipeline/integrity_monitor.hpp) on compass-sim drives
// played in-process, with the reference taken the way the gateway takes it: a swing estimated,
// committed as a CalibrationRecord, integrity_reference() of that record. Samples are
// serial::CompassSample values as the reader delivers them (arrival on the steady clock).
#include "gateway/pipeline/integrity_monitor.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "calib/estimate.hpp"
#include "calib/units.hpp"
#include "gateway/calibration/calibration_record.hpp"
#include "tests/calib/drive_feed.hpp"

namespace cgw::gateway {
namespace {

using calib::deg_to_rad;
using calib::rad_to_deg;

CalibrationRecord committed_swing(sim::SensorModel& model, double rate_hz) {
  const sim::MotionScript swing = sim::MotionScript::parse("rotate 360 36");
  std::vector<calib::CalibrationSample> samples;
  for (double t = 0.0; t < swing.duration_s(); t += 1.0 / rate_hz) {
    calib::CalibrationSample s;
    s.field_sensor = model.read(model.truth(swing.at(t))).field_sensor_uT;
    samples.push_back(s);
  }
  return make_record(calib::estimate(samples), {"hmr3300", "sim"});
}

serial::CompassSample sample_of(double t_s, const sim::DeviceReading& r, bool with_accel) {
  serial::CompassSample s;
  s.arrival = serial::Clock::time_point(
      std::chrono::duration_cast<serial::Clock::duration>(std::chrono::duration<double>(t_s)));
  s.field_sensor_uT = r.field_sensor_uT;
  if (with_accel) s.accel_sensor_g = r.accel_sensor_g;
  return s;
}

TEST(IntegrityMonitor, WithoutASwingGeometryNothingIsKnownAndNothingChanges) {
  calib::test::DriveSetup d;
  sim::SensorModel model = calib::test::make_model(d);
  CalibrationRecord old_file = committed_swing(model, d.rate_hz);
  old_file.swing.reset();  // as loaded from a file written before the monitors

  IntegrityMonitor m;
  m.set_reference(integrity_reference(old_file));
  int changes = 0;
  calib::test::play(sim::MotionScript::parse("drive 5 3; disturb 20 3; drive 1 4"), model,
                    d.rate_hz, [&](double t, const sim::TruthState&, const sim::DeviceReading& r) {
                      changes += m.on_sample(sample_of(t, r, true)).any() ? 1 : 0;
                    });
  EXPECT_EQ(changes, 0);
  EXPECT_FALSE(m.report().reference_known);
  EXPECT_EQ(m.report().mount.counters.samples, 0u);
  EXPECT_EQ(m.report().disturbance.disturbances, 0u);
}

TEST(IntegrityMonitor, ARemountOfTwoDegreesIsSuspectedWithTheNewAnglesWithinTheirSigma) {
  calib::test::DriveSetup d;
  d.seed = 31;
  sim::SensorModel model = calib::test::make_model(d);
  IntegrityMonitor m;
  m.set_reference(integrity_reference(committed_swing(model, d.rate_hz)));
  ASSERT_TRUE(m.report().reference_known);
  EXPECT_EQ(m.report().mount.state, calib::MountState::unknown);

  // The mount moves from (1, -0.5) to (2.6, 0.7) degrees: 2.0 degrees away, after enough
  // turning (4 blocks of 360 degrees, about 14 min of this driving) for a first verdict.
  std::vector<std::pair<double, calib::MountState>> transitions;
  calib::test::play(sim::MotionScript::parse("drive 18 31; remount 2.6 0.7; drive 30 32"), model,
                    d.rate_hz, [&](double t, const sim::TruthState&, const sim::DeviceReading& r) {
                      if (m.on_sample(sample_of(t, r, true)).mount_state) {
                        transitions.emplace_back(t, m.report().mount.state);
                      }
                    });
  ASSERT_FALSE(transitions.empty());
  // Consistent first (before the remount), ShiftSuspected after it, and never back.
  EXPECT_EQ(transitions.front().second, calib::MountState::consistent);
  EXPECT_LT(transitions.front().first, 18 * 60.0);
  EXPECT_EQ(transitions.back().second, calib::MountState::shift_suspected);
  EXPECT_GT(transitions.back().first, 18 * 60.0);
  for (std::size_t i = 1; i < transitions.size(); ++i) {
    EXPECT_NE(transitions[i].second, transitions[i - 1].second) << "a change is reported once";
  }
  const calib::MountMonitorStatus& s = m.report().mount;
  ASSERT_TRUE(s.magnetic);
  EXPECT_NEAR(rad_to_deg(s.magnetic->misalignment.alpha_rad), 2.6,
              3.0 * rad_to_deg(s.magnetic->sigma_alpha_rad));
  EXPECT_NEAR(rad_to_deg(s.magnetic->misalignment.beta_rad), 0.7,
              3.0 * rad_to_deg(s.magnetic->sigma_beta_rad));
  // The suspected shift is part of the heading's sigma.
  EXPECT_GT(m.report().disturbance.heading_sigma_deg, 1.0);
}

TEST(IntegrityMonitor, ADisturbanceIsRaisedAndClearedOnceWithTheHeadingSigma) {
  calib::test::DriveSetup d;
  d.seed = 33;
  sim::SensorModel model = calib::test::make_model(d);
  IntegrityMonitor m;
  m.set_reference(integrity_reference(committed_swing(model, d.rate_hz)));
  const double quiet_sigma = m.report().disturbance.heading_sigma_deg;
  EXPECT_GT(quiet_sigma, 0.0);

  std::vector<std::pair<double, bool>> flags;
  double peak_sigma = 0.0;
  calib::test::play(sim::MotionScript::parse("drive 1 33; disturb 5 3; drive 1 34"), model,
                    d.rate_hz, [&](double t, const sim::TruthState&, const sim::DeviceReading& r) {
                      if (m.on_sample(sample_of(t, r, true)).disturbance) {
                        flags.emplace_back(t, m.report().disturbance.disturbed);
                      }
                      peak_sigma = std::max(peak_sigma, m.report().disturbance.heading_sigma_deg);
                    });
  ASSERT_EQ(flags.size(), 2u);
  EXPECT_TRUE(flags[0].second);
  EXPECT_NEAR(flags[0].first, 60.0, 3.0 / d.rate_hz);
  EXPECT_FALSE(flags[1].second);
  EXPECT_NEAR(flags[1].first, 63.0, 6.0 / d.rate_hz);
  EXPECT_EQ(m.report().disturbance.disturbances, 1u);
  EXPECT_GT(peak_sigma, 3.0 * quiet_sigma);
  EXPECT_NEAR(m.report().disturbance.heading_sigma_deg, quiet_sigma, 1e-12);
}

TEST(IntegrityMonitor, ANewCalibrationStartsTheMonitorAgainAndKeepsTheDisturbanceCount) {
  calib::test::DriveSetup d;
  d.seed = 35;
  sim::SensorModel model = calib::test::make_model(d);
  const CalibrationRecord rec = committed_swing(model, d.rate_hz);
  IntegrityMonitor m;
  m.set_reference(integrity_reference(rec));
  calib::test::play(sim::MotionScript::parse("drive 20 35; disturb 8 2; drive 1 36"), model,
                    d.rate_hz, [&](double t, const sim::TruthState&, const sim::DeviceReading& r) {
                      m.on_sample(sample_of(t, r, true));
                    });
  EXPECT_EQ(m.report().mount.state, calib::MountState::consistent);
  EXPECT_EQ(m.report().disturbance.disturbances, 1u);

  m.set_reference(integrity_reference(rec));
  EXPECT_TRUE(m.report().reference_known);
  EXPECT_EQ(m.report().mount.state, calib::MountState::unknown);
  EXPECT_EQ(m.report().mount.counters.samples, 0u);
  EXPECT_EQ(m.report().disturbance.disturbances, 1u);

  m.set_reference(std::nullopt);  // reverted to no calibration
  EXPECT_FALSE(m.report().reference_known);
  EXPECT_EQ(m.report().disturbance.disturbances, 1u);
}

TEST(IntegrityMonitor, SamplesWithoutAUsableFieldAreNotCounted) {
  calib::test::DriveSetup d;
  sim::SensorModel model = calib::test::make_model(d);
  IntegrityMonitor m;
  m.set_reference(integrity_reference(committed_swing(model, d.rate_hz)));
  serial::CompassSample no_field;
  no_field.heading_sensor_deg = 12.0;
  m.on_sample(no_field);
  serial::CompassSample saturated;
  saturated.field_sensor_uT = Eigen::Vector3d(200.0, 0.0, 0.0);
  saturated.status = serial::DeviceStatus::field_saturated;
  m.on_sample(saturated);
  serial::CompassSample nan_field;
  nan_field.field_sensor_uT = Eigen::Vector3d(std::nan(""), 1.0, 2.0);
  m.on_sample(nan_field);
  EXPECT_EQ(m.report().mount.counters.samples, 0u);
  EXPECT_FALSE(m.report().disturbance.disturbed);

  serial::CompassSample good;
  good.field_sensor_uT = Eigen::Vector3d(20.0, 0.0, 45.0);
  m.on_sample(good);
  EXPECT_EQ(m.report().mount.counters.samples, 1u);
}

}  // namespace
}  // namespace cgw::gateway
