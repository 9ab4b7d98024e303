#include "calib/misalignment.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace {

using cgw::calib::Misalignment;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Misalignment, AlphaAloneMatchesThePapersSingleAngleFormulas) {
  // conventions.md: X = X0 cos a + Z0 sin a, Z = -X0 sin a + Z0 cos a.
  const double a = 5.0 * kDeg;
  const Eigen::Vector3d b(20.0, -7.0, 45.0);
  const Eigen::Vector3d s = cgw::calib::to_sensor_frame({a, 0.0}, b);
  EXPECT_NEAR(s.x(), b.x() * std::cos(a) + b.z() * std::sin(a), 1e-12);
  EXPECT_NEAR(s.y(), b.y(), 1e-12);
  EXPECT_NEAR(s.z(), -b.x() * std::sin(a) + b.z() * std::cos(a), 1e-12);
}

TEST(Misalignment, BodyZInSensorFrameIsTheThirdColumn) {
  const Misalignment m{5.0 * kDeg, 10.0 * kDeg};
  const Eigen::Vector3d n = cgw::calib::sensor_from_body(m).col(2);
  EXPECT_NEAR(n.x(), std::sin(m.alpha_rad), 1e-15);
  EXPECT_NEAR(n.y(), std::cos(m.alpha_rad) * std::sin(m.beta_rad), 1e-15);
  EXPECT_NEAR(n.z(), std::cos(m.alpha_rad) * std::cos(m.beta_rad), 1e-15);
}

TEST(Misalignment, CompensationIsTheExactInverse) {
  const Misalignment m{-12.0 * kDeg, 17.5 * kDeg};
  const Eigen::Vector3d b(31.0, -4.0, 52.0);
  const Eigen::Vector3d back = cgw::calib::to_body_frame(m, cgw::calib::to_sensor_frame(m, b));
  EXPECT_LT((back - b).norm(), 1e-12);
  EXPECT_NEAR(cgw::calib::sensor_from_body(m).determinant(), 1.0, 1e-14);
}

}  // namespace

namespace {

TEST(Misalignment, SmallAngleFormIsTheFirstOrderInverse) {
  // At the paper's +-20 arc-minutes the small-angle Eq. 2 agrees with M^T to second order ...
  const Misalignment small{20.0 / 60.0 * kDeg, -20.0 / 60.0 * kDeg};
  const Eigen::Vector3d s(25.0, -10.0, 40.0);
  const double field = s.norm();
  EXPECT_LT((cgw::calib::to_body_frame_small_angle(small, s) - cgw::calib::to_body_frame(small, s))
                .norm(),
            1e-4 * field);  // angle^2 = 3.4e-5; no compensation at all would be 6e-3
  // ... and at 5/10 degrees it is visibly wrong (conventions.md).
  const Misalignment big{5.0 * kDeg, 10.0 * kDeg};
  EXPECT_GT(
      (cgw::calib::to_body_frame_small_angle(big, s) - cgw::calib::to_body_frame(big, s)).norm(),
      1e-2 * field);
}

TEST(Misalignment, BodyZRoundTripsThroughTheAngles) {
  for (double a : {-20.0, -3.0, 0.0, 7.5, 20.0}) {
    for (double b : {-20.0, -0.1, 0.0, 12.0, 20.0}) {
      const Misalignment m{a * kDeg, b * kDeg};
      const Eigen::Vector3d n = cgw::calib::body_z_in_sensor(m);
      EXPECT_NEAR(n.norm(), 1.0, 1e-15);
      const Misalignment back = cgw::calib::misalignment_from_body_z(3.0 * n);  // any length
      EXPECT_NEAR(back.alpha_rad, m.alpha_rad, 1e-15);
      EXPECT_NEAR(back.beta_rad, m.beta_rad, 1e-15);
    }
  }
}

}  // namespace
