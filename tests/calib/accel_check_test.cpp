// The accelerometer cross-check: mean gravity direction as a second estimate of body z.
#include "calib/accel_check.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "calib/attitude.hpp"
#include "calib/units.hpp"
#include "tests/calib/swing_simulator.hpp"

namespace cgw::calib {
namespace {

TEST(AccelCheck, NoTiltDataNoCheck) {
  test::SwingSpec s;
  EXPECT_FALSE(accel_cross_check(test::simulate_swing(s), {}).has_value());
}

TEST(AccelCheck, LevelSwingAccelerometerGivesTheMounting) {
  test::SwingSpec s;
  s.mounting = {deg_to_rad(-3.0), deg_to_rad(8.0)};
  s.with_accel = true;
  const auto c = accel_cross_check(test::simulate_swing(s), s.mounting);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->samples, s.samples);
  EXPECT_NEAR(rad_to_deg(c->misalignment.alpha_rad), -3.0, 1e-10);
  EXPECT_NEAR(rad_to_deg(c->misalignment.beta_rad), 8.0, 1e-10);
  EXPECT_NEAR(c->angle_between_rad, 0.0, 1e-12);
}

TEST(AccelCheck, PitchAndRollPathAgreesAndReportsTheDifference) {
  test::SwingSpec s;
  s.mounting = {deg_to_rad(2.0), deg_to_rad(-1.0)};
  s.with_tilt = true;
  const Misalignment magnetic{deg_to_rad(2.5), deg_to_rad(-1.0)};
  const auto c = accel_cross_check(test::simulate_swing(s), magnetic);
  ASSERT_TRUE(c);
  EXPECT_NEAR(rad_to_deg(c->misalignment.alpha_rad), 2.0, 1e-10);
  EXPECT_NEAR(rad_to_deg(c->delta_alpha_rad), -0.5, 1e-10);
  EXPECT_NEAR(rad_to_deg(c->delta_beta_rad), 0.0, 1e-10);
  EXPECT_NEAR(rad_to_deg(c->angle_between_rad), 0.5, 1e-3);
}

TEST(AccelCheck, FullSwingOnASlopeAveragesTheConeToBodyZ) {
  // The carrier turns about its own z on a flat surface sloped 6 degrees: gravity traces a cone
  // about body z; its mean over a full uniform turn is body z.
  const Misalignment m{deg_to_rad(1.0), deg_to_rad(2.0)};
  const Eigen::Matrix3d slope = body_from_nav(0.0, deg_to_rad(6.0), 0.0);
  std::vector<CalibrationSample> samples;
  for (int i = 0; i < 360; ++i) {
    const Eigen::Matrix3d cbn = body_from_nav(deg_to_rad(i), 0.0, 0.0) * slope;
    CalibrationSample cs;
    cs.field_sensor = Eigen::Vector3d::Zero();
    cs.accel_sensor = sensor_from_body(m) * cbn * Eigen::Vector3d(0.0, 0.0, -1.0);
    samples.push_back(cs);
  }
  const auto c = accel_cross_check(samples, m);
  ASSERT_TRUE(c);
  EXPECT_NEAR(rad_to_deg(c->angle_between_rad), 0.0, 1e-9);
}

}  // namespace
}  // namespace cgw::calib
