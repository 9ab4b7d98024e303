// The field disturbance detector (calib/field_disturbance.hpp) on compass-sim drives played
// in-process: quiet on an ordinary drive, `disturb 5 3` raised within a few samples and cleared
// after, the heading sigma rising and falling with it, hysteresis against a single spike.
#include "calib/field_disturbance.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "calib/units.hpp"
#include "tests/calib/drive_feed.hpp"

namespace cgw::calib {
namespace {

using test::DriveSetup;

TEST(FieldDisturbance, QuietThroughAnOrdinaryDriveWithAndWithoutTilt) {
  for (bool with_tilt : {true, false}) {
    DriveSetup d;
    d.seed = 21;
    sim::SensorModel model = test::make_model(d);
    FieldDisturbanceDetector det({}, test::calibrate(model, d.rate_hz));
    double worst_mag = 0.0, worst_inc = 0.0;
    test::play(sim::MotionScript::parse("drive 30 21"), model, d.rate_hz,
               [&](double, const sim::TruthState&, const sim::DeviceReading& r) {
                 const auto& s =
                     det.add(r.field_sensor_uT, with_tilt ? test::tilt_of(r) : SensorTilt{});
                 worst_mag = std::max(worst_mag, std::abs(s.magnitude_deviation));
                 worst_inc = std::max(worst_inc, std::abs(s.inclination_deviation_deg));
               });
    std::printf(
        "ordinary drive (tilt %d): worst |dF| %.2f uT (threshold %.2f), worst |dI| %.2f "
        "deg (threshold %.2f)\n",
        with_tilt, worst_mag, det.magnitude_threshold(), worst_inc,
        det.inclination_threshold_deg(with_tilt));
    EXPECT_EQ(det.status().disturbances, 0u) << with_tilt;
    EXPECT_FALSE(det.status().disturbed);
  }
}

TEST(FieldDisturbance, FiveMicroteslaForThreeSecondsRaisesAndClearsTheFlag) {
  DriveSetup d;
  d.seed = 22;
  sim::SensorModel model = test::make_model(d);
  FieldDisturbanceDetector det({}, test::calibrate(model, d.rate_hz));
  const double quiet_sigma = det.status().heading_sigma_deg;
  EXPECT_GT(quiet_sigma, 0.0);
  EXPECT_LT(quiet_sigma, 1.5);
  std::optional<double> raised_at, cleared_at;
  double peak_sigma = 0.0, sigma_after = 0.0;
  test::play(sim::MotionScript::parse("drive 1 22; disturb 5 3; drive 1 23"), model, d.rate_hz,
             [&](double t, const sim::TruthState&, const sim::DeviceReading& r) {
               const auto& s = det.add(r.field_sensor_uT, test::tilt_of(r));
               if (s.disturbed && !raised_at) raised_at = t;
               if (raised_at && !s.disturbed && !cleared_at) cleared_at = t;
               peak_sigma = std::max(peak_sigma, s.heading_sigma_deg);
               sigma_after = s.heading_sigma_deg;
             });
  ASSERT_TRUE(raised_at);
  ASSERT_TRUE(cleared_at);
  std::printf(
      "disturb 5 3 at t=60 s: raised at %.3f s, cleared at %.3f s, heading sigma %.2f -> "
      "%.2f -> %.2f deg\n",
      *raised_at, *cleared_at, quiet_sigma, peak_sigma, sigma_after);
  EXPECT_GE(*raised_at, 60.0);
  EXPECT_LE(*raised_at, 60.0 + 3.0 / d.rate_hz + 1e-9);  // within 3 samples
  EXPECT_GE(*cleared_at, 63.0);
  EXPECT_LE(*cleared_at, 63.0 + 6.0 / d.rate_hz + 1e-9);  // clear_samples = 5, plus one
  EXPECT_EQ(det.status().disturbances, 1u);
  EXPECT_GT(peak_sigma, 3.0 * quiet_sigma);
  EXPECT_NEAR(sigma_after, quiet_sigma, 1e-12);
}

TEST(FieldDisturbance, OneSpikeDoesNotRaiseTheFlag) {
  DriveSetup d;
  d.field_noise_uT = 0.0;
  sim::SensorModel model = test::make_model(d);
  const CalibrationReference ref = test::calibrate(model, d.rate_hz);
  FieldDisturbanceDetector det({}, ref);
  const Eigen::Vector3d quiet = model.truth({0.0, 0.0, 0.0}).field_sensor_uT;
  det.add(quiet);
  det.add(quiet * 1.3);  // one sample 30 % off
  EXPECT_FALSE(det.status().disturbed);
  EXPECT_GT(det.status().magnitude_deviation, 10.0);
  det.add(quiet);
  det.add(quiet * 1.3);
  det.add(quiet * 1.3);  // two in a row: raised
  EXPECT_TRUE(det.status().disturbed);
  // In the hysteresis band (between clear_ratio and 1 of the threshold) it stays raised.
  const double band = 0.85 * det.magnitude_threshold() / quiet.norm();
  for (int i = 0; i < 20; ++i)
    det.add(quiet * (1.0 + band));
  EXPECT_TRUE(det.status().disturbed);
  for (int i = 0; i < 5; ++i)
    det.add(quiet);
  EXPECT_FALSE(det.status().disturbed);
  EXPECT_EQ(det.status().disturbances, 1u);
}

TEST(FieldDisturbance, ThresholdsComeFromTheCalibrationsNoise) {
  CalibrationReference ref;
  ref.radius = 20.0;
  ref.plane_offset = 45.0;
  ref.noise_sigma = 0.5;
  FieldDisturbanceDetector det({}, ref);
  EXPECT_DOUBLE_EQ(det.magnitude_threshold(), 3.0);  // 6 sigma
  ref.noise_sigma = 0.05;
  det.set_reference(ref);
  EXPECT_DOUBLE_EQ(det.magnitude_threshold(), 1.0);  // the floor
  EXPECT_DOUBLE_EQ(det.inclination_threshold_deg(false), 8.0);
  // Mount sigma 0.1 deg at an inclination of atan(45/20): tan(I) * 0.1 deg of heading.
  ref.sigma_alpha_rad = ref.sigma_beta_rad = deg_to_rad(0.1);
  ref.noise_sigma = 0.0;
  det.set_reference(ref);
  EXPECT_NEAR(rad_to_deg(det.calibrated_heading_sigma_rad()), 0.1 * 45.0 / 20.0, 1e-12);
}

}  // namespace
}  // namespace cgw::calib
