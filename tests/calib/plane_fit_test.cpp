// The one-step plane estimator: exact on noise-free data for any angle, arc, speed, hard iron
// and field; uncertainties that match the Monte Carlo spread.
#include "calib/plane_fit.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "calib/units.hpp"
#include "tests/calib/monte_carlo.hpp"
#include "tests/calib/swing_simulator.hpp"

namespace cgw::calib {
namespace {

double max_error_deg(const Misalignment& got, const Misalignment& want) {
  return rad_to_deg(
      std::max(std::abs(got.alpha_rad - want.alpha_rad), std::abs(got.beta_rad - want.beta_rad)));
}

TEST(PlaneFit, NeedsThreePoints) {
  const std::vector<Eigen::Vector3d> two = {{1, 2, 3}, {4, 5, 6}};
  EXPECT_FALSE(fit_plane(two).has_value());
}

TEST(PlaneFit, NormalIsBodyZOrientedDown) {
  test::SwingSpec s;
  s.mounting = {deg_to_rad(3.0), deg_to_rad(-7.0)};
  s.axial = -300.0;  // field pointing up along the axis: the normal must still have n_z > 0
  const auto fit = fit_plane(test::fields_of(test::simulate_swing(s)));
  ASSERT_TRUE(fit);
  EXPECT_GT(fit->normal.z(), 0.0);
  EXPECT_LT((fit->normal - body_z_in_sensor(s.mounting)).norm(), 1e-12);
}

// The random cases of the issue: alpha, beta uniform in +-20 deg, full and partial arcs down to
// 60 deg, uneven rotation speed, hard iron, any H/V.
TEST(PlaneFit, RecoversRandomAnglesToOneNanodegreeOnNoiseFreeData) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> angle(-20.0, 20.0);
  std::uniform_real_distribution<double> span(60.0, 360.0);
  std::uniform_real_distribution<double> start(0.0, 360.0);
  std::uniform_real_distribution<double> field(-600.0, 600.0);
  std::uniform_real_distribution<double> radius(5.0, 500.0);
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    test::SwingSpec s;
    s.mounting = {deg_to_rad(angle(rng)), deg_to_rad(angle(rng))};
    s.radius = radius(rng);
    s.axial = field(rng);
    s.span_deg = trial % 5 == 0 ? 360.0 : (trial % 5 == 1 ? 60.0 : span(rng));
    s.start_deg = start(rng);
    s.uneven_speed = trial % 2 == 0;
    s.hard_iron_body = Eigen::Vector3d(field(rng), field(rng), field(rng));
    s.samples = 50 + static_cast<std::size_t>(trial) * 7 % 2000;
    const auto fit = fit_plane(test::fields_of(test::simulate_swing(s)));
    ASSERT_TRUE(fit);
    const double e = max_error_deg(fit->misalignment, s.mounting);
    worst = std::max(worst, e);
    ASSERT_LT(e, 1e-9) << "trial " << trial << " span " << s.span_deg << " R " << s.radius << " V "
                       << s.axial;
  }
  RecordProperty("worst_error_deg", std::to_string(worst));
}

TEST(PlaneFit, SigmaFormulaMatchesConventionsOnAFullCircle) {
  // conventions.md: sigma = 0.5, R = 200, N = 720 -> about 0.0075 deg.
  test::SwingSpec s;
  s.noise = 0.5;
  s.radius = 200.0;
  s.samples = 720;
  const auto fit = fit_plane(test::fields_of(test::simulate_swing(s)));
  ASSERT_TRUE(fit);
  EXPECT_NEAR(rad_to_deg(fit->sigma_alpha_rad), 0.0075, 0.0075 * 0.1);
  EXPECT_NEAR(rad_to_deg(fit->sigma_beta_rad), 0.0075, 0.0075 * 0.1);
  EXPECT_NEAR(fit->noise_sigma, 0.5, 0.05);
}

using test::AnglesWithSigma;
using test::expect_within_20_percent;
using test::monte_carlo;
using test::MonteCarlo;

AnglesWithSigma plane_fit_of(const std::vector<CalibrationSample>& samples) {
  const auto f = fit_plane(test::fields_of(samples));
  return {f->misalignment, f->sigma_alpha_rad, f->sigma_beta_rad};
}

TEST(PlaneFitMonteCarlo, ReportedSigmaMatchesSpreadOnAFullCircle) {
  test::SwingSpec s;
  s.mounting = {deg_to_rad(2.0), deg_to_rad(-3.0)};
  s.noise = 0.5;
  s.samples = 720;
  expect_within_20_percent(monte_carlo(s, 300, plane_fit_of), "plane, full circle");
}

TEST(PlaneFitMonteCarlo, ReportedSigmaMatchesSpreadOnAPartialArc) {
  // Geometry differs per axis on a 120-degree arc: the sigmas must follow it.
  test::SwingSpec s;
  s.mounting = {deg_to_rad(-4.0), deg_to_rad(6.0)};
  s.noise = 1.0;
  s.span_deg = 120.0;
  s.start_deg = 30.0;
  s.samples = 400;
  s.hard_iron_body = Eigen::Vector3d(40.0, -25.0, 10.0);
  const MonteCarlo mc = monte_carlo(s, 300, plane_fit_of);
  expect_within_20_percent(mc, "plane, 120-degree arc");
  EXPECT_GT(std::max(mc.spread_alpha, mc.spread_beta) / std::min(mc.spread_alpha, mc.spread_beta),
            1.5);  // the arc makes one axis much better determined than the other
}

}  // namespace
}  // namespace cgw::calib
