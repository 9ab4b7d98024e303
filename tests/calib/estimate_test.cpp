// estimate(): the full result on constructed swings, and every reason code provoked by a case
// built to provoke it (and only it, where the physics allows).
#include "calib/estimate.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "calib/units.hpp"
#include "tests/calib/swing_simulator.hpp"

namespace cgw::calib {
namespace {

test::SwingSpec good_swing() {
  test::SwingSpec s;
  s.mounting = {deg_to_rad(1.5), deg_to_rad(-2.5)};
  s.radius = 200.0;
  s.axial = 420.0;
  s.noise = 0.5;
  s.samples = 720;
  s.hard_iron_body = Eigen::Vector3d(35.0, -20.0, 12.0);
  return s;
}

std::vector<Reason> reasons_of(const CalibrationResult& r) {
  return r.reasons;
}

TEST(Estimate, GoodSwingIsGoodWithNoReasons) {
  const CalibrationResult r = estimate(test::simulate_swing(good_swing()));
  EXPECT_EQ(r.quality, Quality::good);
  EXPECT_TRUE(r.reasons.empty());
  EXPECT_EQ(r.method, Method::plane);
  EXPECT_EQ(r.samples, 720u);
  EXPECT_NEAR(r.coverage_deg, 360.0, 1e-9);
  EXPECT_LT(r.largest_gap_deg, 1.5);  // 0.5 deg apart, jittered by the noise
  EXPECT_NEAR(r.radius, 200.0, 0.2);
  // plane offset: V + the hard iron along body z.
  EXPECT_NEAR(r.plane_offset, 432.0, 0.2);
  EXPECT_NEAR(r.residual_rms, 0.5, 0.05);
  ASSERT_EQ(r.iterations.size(), 1u);
  EXPECT_EQ(r.iterations[0].alpha_rad, r.misalignment.alpha_rad);
  EXPECT_NEAR(rad_to_deg(r.misalignment.alpha_rad), 1.5, 5.0 * rad_to_deg(r.sigma_alpha_rad));
  EXPECT_NEAR(rad_to_deg(r.misalignment.beta_rad), -2.5, 5.0 * rad_to_deg(r.sigma_beta_rad));
  EXPECT_NEAR(rad_to_deg(r.sigma_alpha_rad), 0.0075, 0.001);
  EXPECT_LT((r.normal - body_z_in_sensor(good_swing().mounting)).norm(), 1e-3);
  ASSERT_TRUE(r.in_plane_iron.has_value());
  EXPECT_NEAR(r.in_plane_iron->hard_iron_body_xy.x(), 35.0, 0.2);
  EXPECT_NEAR(r.in_plane_iron->hard_iron_body_xy.y(), -20.0, 0.2);
  ASSERT_TRUE(r.deviation.has_value());
  EXPECT_FALSE(r.deviation->a_deg.has_value());
  EXPECT_FALSE(r.accel_check.has_value());
}

TEST(Estimate, PaperMethodKeepsItsIterations) {
  EstimatorOptions o;
  o.method = Method::paper;
  o.tolerance_deg = 1e-9;
  test::SwingSpec s = good_swing();
  s.noise = 0.0;
  s.mounting = {deg_to_rad(5.0), deg_to_rad(10.0)};
  const CalibrationResult r = estimate(test::simulate_swing(s), o);
  EXPECT_EQ(r.method, Method::paper);
  EXPECT_GT(r.iterations.size(), 2u);
  EXPECT_NEAR(rad_to_deg(r.misalignment.alpha_rad), 5.0, 1e-7);
  EXPECT_NEAR(rad_to_deg(r.misalignment.beta_rad), 10.0, 1e-7);
  EXPECT_EQ(r.quality, Quality::good) << testing::PrintToString(reasons_of(r).size());
}

TEST(Estimate, EmptyInputIsRejectedNotACrash) {
  const CalibrationResult r = estimate({});
  EXPECT_EQ(r.quality, Quality::rejected);
  EXPECT_TRUE(r.has(Reason::too_few_samples));
  EXPECT_EQ(r.samples, 0u);
}

TEST(EstimateReasons, TooFewSamples) {
  test::SwingSpec s = good_swing();
  s.samples = 12;
  const CalibrationResult r = estimate(test::simulate_swing(s));
  EXPECT_EQ(r.quality, Quality::rejected);
  EXPECT_TRUE(r.has(Reason::too_few_samples));
  EXPECT_EQ(r.samples, 12u);
}

TEST(EstimateReasons, InsufficientCoverageIsPoorBelow300) {
  test::SwingSpec s = good_swing();
  s.span_deg = 200.0;
  const CalibrationResult r = estimate(test::simulate_swing(s));
  EXPECT_EQ(r.quality, Quality::poor);
  EXPECT_EQ(r.reasons, std::vector<Reason>{Reason::insufficient_coverage});
  EXPECT_NEAR(r.coverage_deg, 200.0, 0.5);
  EXPECT_NEAR(r.largest_gap_deg, 160.0, 0.5);
}

TEST(EstimateReasons, InsufficientCoverageIsRejectedBelow90) {
  test::SwingSpec s = good_swing();
  s.span_deg = 60.0;
  const CalibrationResult r = estimate(test::simulate_swing(s));
  EXPECT_EQ(r.quality, Quality::rejected);
  EXPECT_TRUE(r.has(Reason::insufficient_coverage));
  EXPECT_NEAR(r.coverage_deg, 60.0, 1.0);
}

TEST(EstimateReasons, FieldNearlyParallelToAxis) {
  // The paper's "plane 4": the rotation axis almost along the field, R tiny against |field|.
  test::SwingSpec s = good_swing();
  s.radius = 5.0;
  s.axial = 480.0;
  const CalibrationResult r = estimate(test::simulate_swing(s));
  EXPECT_EQ(r.quality, Quality::rejected);
  EXPECT_TRUE(r.has(Reason::field_nearly_parallel_to_axis));
  // The uncertainty says the same thing: 40 times worse than with R = 200.
  EXPECT_GT(rad_to_deg(r.sigma_alpha_rad), 0.2);
}

TEST(EstimateReasons, FieldNearlyParallelIsPoorInTheMiddleBand) {
  test::SwingSpec s = good_swing();
  s.radius = 40.0;  // R / |F| ~ 0.09
  const CalibrationResult r = estimate(test::simulate_swing(s));
  EXPECT_EQ(r.quality, Quality::poor);
  EXPECT_EQ(r.reasons, std::vector<Reason>{Reason::field_nearly_parallel_to_axis});
}

TEST(EstimateReasons, NotPlanarWhenTheCarrierWobbles) {
  // The carrier pitches +-2 degrees twice per turn while turning: not one plane.
  test::SwingSpec s = good_swing();
  auto samples = test::simulate_swing(s);
  const Eigen::Matrix3d m = sensor_from_body(s.mounting);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double psi = deg_to_rad(test::heading_at(s, i));
    const double wobble = deg_to_rad(2.0) * std::sin(2.0 * psi);
    const Eigen::Vector3d body(s.radius * std::cos(psi), -s.radius * std::sin(psi), s.axial);
    samples[i].field_sensor = m * rotation_y(wobble) * body;
  }
  const CalibrationResult r = estimate(samples);
  EXPECT_EQ(r.quality, Quality::rejected);
  EXPECT_TRUE(r.has(Reason::not_planar));
  EXPECT_GT(r.residual_rms, 10.0 * r.noise_sigma);
}

TEST(EstimateReasons, NotPlanarWhenTheSensorMovedHalfway) {
  test::SwingSpec first = good_swing();
  test::SwingSpec second = good_swing();
  second.mounting.alpha_rad += deg_to_rad(3.0);
  auto a = test::simulate_swing(first);
  const auto b = test::simulate_swing(second);
  for (std::size_t i = a.size() / 2; i < a.size(); ++i)
    a[i] = b[i];
  const CalibrationResult r = estimate(a);
  EXPECT_TRUE(r.has(Reason::not_planar));
  EXPECT_EQ(r.quality, Quality::rejected);
}

TEST(EstimateReasons, PlainNoiseIsNotFlaggedNotPlanar) {
  // Anisotropic noise (z three times noisier, like a separate Z sensor chip) must not trip it.
  test::SwingSpec s = good_swing();
  auto samples = test::simulate_swing(s);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.5);
  for (auto& x : samples)
    x.field_sensor.z() += g(rng);
  const CalibrationResult r = estimate(samples);
  EXPECT_FALSE(r.has(Reason::not_planar));
  EXPECT_LT(r.residual_rms, 1.5 * r.noise_sigma);
  EXPECT_EQ(r.quality, Quality::good);
}

TEST(EstimateReasons, QuantisedDataIsNotFlaggedNotPlanar) {
  // A coarse sensor (LSB 0.3 with R 20) turning slowly, noise below one LSB: the quantisation
  // error varies slowly and leaves the plane smoothly; it must not read as non-planar motion.
  test::SwingSpec s;
  s.mounting = {deg_to_rad(1.0), deg_to_rad(-2.0)};
  s.radius = 20.0;
  s.axial = 45.0;
  s.noise = 0.02;
  s.samples = 3600;
  auto samples = test::simulate_swing(s);
  for (auto& x : samples)
    x.field_sensor = (x.field_sensor / 0.3).array().round() * 0.3;
  const CalibrationResult r = estimate(samples);
  EXPECT_FALSE(r.has(Reason::not_planar));
  EXPECT_EQ(r.quality, Quality::good);
  EXPECT_NEAR(r.noise_sigma, 0.3 / std::sqrt(12.0), 0.01);
  EXPECT_NEAR(rad_to_deg(r.misalignment.alpha_rad), 1.0, 0.1);
}

TEST(EstimateReasons, AnglesOutOfRange) {
  test::SwingSpec s = good_swing();
  s.mounting = {deg_to_rad(25.0), deg_to_rad(3.0)};
  CalibrationResult r = estimate(test::simulate_swing(s));
  EXPECT_EQ(r.quality, Quality::rejected);
  EXPECT_EQ(r.reasons, std::vector<Reason>{Reason::angles_out_of_range});
  EXPECT_NEAR(rad_to_deg(r.misalignment.alpha_rad), 25.0, 0.05);  // still exact, just refused
  EstimatorOptions o;
  o.max_angle_deg = 30.0;
  r = estimate(test::simulate_swing(s), o);
  EXPECT_EQ(r.quality, Quality::good);
}

TEST(EstimateReasons, NotConvergedWhenThePaperMethodRunsOutOfIterations) {
  EstimatorOptions o;
  o.method = Method::paper;
  o.max_iterations = 2;
  o.tolerance_deg = 1e-6;
  test::SwingSpec s = good_swing();
  s.mounting = {deg_to_rad(5.0), deg_to_rad(10.0)};
  const CalibrationResult r = estimate(test::simulate_swing(s), o);
  EXPECT_EQ(r.quality, Quality::poor);
  EXPECT_EQ(r.reasons, std::vector<Reason>{Reason::not_converged});
  EXPECT_EQ(r.iterations.size(), 2u);
}

TEST(EstimateReasons, AccelDisagrees) {
  test::SwingSpec s = good_swing();
  s.with_accel = true;
  s.accel_noise = 0.002;
  auto samples = test::simulate_swing(s);
  CalibrationResult r = estimate(samples);
  ASSERT_TRUE(r.accel_check.has_value());
  EXPECT_FALSE(r.has(Reason::accel_disagrees));
  EXPECT_EQ(r.quality, Quality::good);
  // An accelerometer tilted 3 degrees against the magnetometer (or a 3-degree slope on a
  // partial swing): the two estimates of body z disagree.
  for (auto& x : samples)
    *x.accel_sensor = rotation_x(deg_to_rad(3.0)) * *x.accel_sensor;
  r = estimate(samples);
  EXPECT_EQ(r.quality, Quality::poor);
  EXPECT_EQ(r.reasons, std::vector<Reason>{Reason::accel_disagrees});
  EXPECT_NEAR(rad_to_deg(r.accel_check->angle_between_rad), 3.0, 0.05);
}

TEST(EstimateReasons, NonFiniteInputIsIgnoredAndFlagged) {
  auto samples = test::simulate_swing(good_swing());
  samples[10].field_sensor.x() = std::numeric_limits<double>::quiet_NaN();
  samples[20].field_sensor.z() = std::numeric_limits<double>::infinity();
  const CalibrationResult r = estimate(samples);
  EXPECT_EQ(r.samples, 718u);
  EXPECT_EQ(r.quality, Quality::poor);
  EXPECT_EQ(r.reasons, std::vector<Reason>{Reason::non_finite_input});
}

TEST(EstimateReasons, AllCodesAreStableStrings) {
  EXPECT_EQ(to_string(Reason::too_few_samples), "too_few_samples");
  EXPECT_EQ(to_string(Reason::insufficient_coverage), "insufficient_coverage");
  EXPECT_EQ(to_string(Reason::field_nearly_parallel_to_axis), "field_nearly_parallel_to_axis");
  EXPECT_EQ(to_string(Reason::not_planar), "not_planar");
  EXPECT_EQ(to_string(Reason::angles_out_of_range), "angles_out_of_range");
  EXPECT_EQ(to_string(Reason::not_converged), "not_converged");
  EXPECT_EQ(to_string(Reason::accel_disagrees), "accel_disagrees");
  EXPECT_EQ(to_string(Reason::non_finite_input), "non_finite_input");
  EXPECT_EQ(reason_from_string("not_planar"), Reason::not_planar);
  EXPECT_FALSE(reason_from_string("bogus").has_value());
  EXPECT_EQ(to_string(Quality::poor), "poor");
  EXPECT_EQ(quality_from_string("rejected"), Quality::rejected);
  EXPECT_EQ(method_from_string("paper"), Method::paper);
  EXPECT_FALSE(method_from_string("Plane").has_value());
}

}  // namespace
}  // namespace cgw::calib
