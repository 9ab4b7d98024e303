// The seed paper's simulation (its section 1.4) reproduced in our convention: the reference
// figures of docs/conventions.md, and the paper method's known fragility on partial arcs.
#include "calib/paper_method.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "calib/units.hpp"
#include "tests/calib/monte_carlo.hpp"
#include "tests/calib/swing_simulator.hpp"

namespace cgw::calib {
namespace {

std::vector<Eigen::Vector3d> paper_simulation(double span_deg = 360.0) {
  test::SwingSpec s = test::paper_simulation_spec();
  s.span_deg = span_deg;
  return test::fields_of(test::simulate_swing(s));
}

TEST(PaperMethod, ReproducesThePapersFirstIteration) {
  const PaperFit f = fit_paper(paper_simulation(), 1, 0.0);
  ASSERT_EQ(f.steps.size(), 1u);
  EXPECT_NEAR(rad_to_deg(f.steps[0].alpha_rad), 4.9244, 1e-4);
  EXPECT_NEAR(rad_to_deg(f.steps[0].beta_rad), 9.9233, 1e-4);  // the paper prints 9.9237
}

TEST(PaperMethod, ReproducesTheSecondIncrementAndTheSum) {
  const PaperFit f = fit_paper(paper_simulation(), 2, 0.0);
  ASSERT_EQ(f.steps.size(), 2u);
  EXPECT_NEAR(rad_to_deg(f.steps[1].alpha_rad), 0.0756, 1e-4);
  EXPECT_NEAR(rad_to_deg(f.steps[1].beta_rad), 0.0764, 1e-4);  // the paper prints 0.0760
  EXPECT_NEAR(rad_to_deg(f.misalignment.alpha_rad), 5.0000, 1e-4);
  EXPECT_NEAR(rad_to_deg(f.misalignment.beta_rad), 9.9997, 1e-4);
  EXPECT_FALSE(f.converged);
}

TEST(PaperMethod, SmallAngleCompensationIsBiasedAsConventionsSays) {
  const PaperFit f = fit_paper(paper_simulation(), 4, 0.0, PaperCompensation::small_angle);
  EXPECT_NEAR(rad_to_deg(f.misalignment.alpha_rad), 5.0901, 1e-4);
  EXPECT_NEAR(rad_to_deg(f.misalignment.beta_rad), 10.1028, 1e-4);
}

TEST(PaperMethod, ResultDoesNotDependOnFieldOrSampleCount) {
  test::SwingSpec s;
  s.mounting = {deg_to_rad(5.0), deg_to_rad(10.0)};
  s.radius = 17.0;
  s.axial = -55.0;
  s.samples = 1000;
  const PaperFit f = fit_paper(test::fields_of(test::simulate_swing(s)), 1, 0.0);
  EXPECT_NEAR(rad_to_deg(f.steps[0].alpha_rad), 4.9244, 1e-4);
  EXPECT_NEAR(rad_to_deg(f.steps[0].beta_rad), 9.9233, 1e-4);
}

TEST(PaperMethod, IteratesToTheTruthOnAFullUniformCircle) {
  const PaperFit f = fit_paper(paper_simulation(), 50, deg_to_rad(1e-9));
  EXPECT_TRUE(f.converged);
  EXPECT_LT(f.steps.size(), 50u);
  EXPECT_NEAR(rad_to_deg(f.misalignment.alpha_rad), 5.0, 1e-8);
  EXPECT_NEAR(rad_to_deg(f.misalignment.beta_rad), 10.0, 1e-8);
}

// conventions.md quotes "off by 0.17 deg on a 200-degree arc after 2 iterations, by 0.5 deg on
// a 90-degree arc after 20 iterations" without saying where the arc lies. The error depends
// strongly on that (the OLS slope of Z on X picks up Y's share of Z wherever X and Y correlate
// over the arc): over arcs starting every 10 degrees it ranges from 0 to 3.7 deg (200 deg,
// 2 iterations) and from 0 to 1.8 deg (90 deg, 20 iterations). The test pins that range;
// docs/calibration.md tabulates it next to the plane fit's error on the same data.
double paper_error_deg(double start_deg, double span_deg, int iterations) {
  test::SwingSpec s = test::paper_simulation_spec();
  s.start_deg = start_deg;
  s.span_deg = span_deg;
  const PaperFit f = fit_paper(test::fields_of(test::simulate_swing(s)), iterations, 0.0);
  return std::max(std::abs(rad_to_deg(f.misalignment.alpha_rad) - 5.0),
                  std::abs(rad_to_deg(f.misalignment.beta_rad) - 10.0));
}

TEST(PaperMethod, IsOffOnPartialArcsDependingOnWhereTheArcLies) {
  double min200 = 1e9, max200 = 0.0, min90 = 1e9, max90 = 0.0;
  for (int start = 0; start < 360; start += 10) {
    const double e200 = paper_error_deg(start, 200.0, 2);
    const double e90 = paper_error_deg(start, 90.0, 20);
    min200 = std::min(min200, e200);
    max200 = std::max(max200, e200);
    min90 = std::min(min90, e90);
    max90 = std::max(max90, e90);
  }
  EXPECT_NEAR(max200, 3.69, 0.01);
  EXPECT_LT(min200, 1e-2);
  EXPECT_NEAR(max90, 1.81, 0.01);
  EXPECT_LT(min90, 1e-3);
  // The arc starting at 0 (heading north): the figures in docs/calibration.md.
  EXPECT_NEAR(paper_error_deg(0.0, 200.0, 2), 0.703, 1e-3);
  EXPECT_NEAR(paper_error_deg(0.0, 90.0, 20), 1.253, 1e-3);
}

TEST(PaperMethod, RecordsEveryIncrementAndStopsAtTheTolerance) {
  const PaperFit f = fit_paper(paper_simulation(), 20, deg_to_rad(1e-3));
  ASSERT_GE(f.steps.size(), 2u);
  double sa = 0.0, sb = 0.0;
  for (const auto& st : f.steps) {
    sa += st.alpha_rad;
    sb += st.beta_rad;
  }
  EXPECT_DOUBLE_EQ(sa, f.misalignment.alpha_rad);
  EXPECT_DOUBLE_EQ(sb, f.misalignment.beta_rad);
  EXPECT_TRUE(f.converged);
  EXPECT_LT(std::abs(f.steps.back().alpha_rad), deg_to_rad(1e-3));
  EXPECT_GE(std::abs(f.steps[f.steps.size() - 2].alpha_rad), deg_to_rad(1e-3));
}

TEST(PaperMethodMonteCarlo, ReportedSigmaMatchesSpreadOnAFullCircle) {
  test::SwingSpec s;
  s.mounting = {deg_to_rad(5.0), deg_to_rad(10.0)};
  s.noise = 0.5;
  s.samples = 720;
  const auto paper = [](const std::vector<CalibrationSample>& samples) {
    const PaperFit f = fit_paper(test::fields_of(samples), 30, deg_to_rad(1e-7));
    return test::AnglesWithSigma{f.misalignment, f.sigma_alpha_rad, f.sigma_beta_rad};
  };
  const test::MonteCarlo mc = test::monte_carlo(s, 300, paper);
  test::expect_within_20_percent(mc, "paper, full circle");
  // Unbiased within the noise on a full uniform circle.
  EXPECT_LT(std::abs(mc.mean_error_alpha), 4.0 * mc.spread_alpha / std::sqrt(300.0));
  EXPECT_LT(std::abs(mc.mean_error_beta), 4.0 * mc.spread_beta / std::sqrt(300.0));
}

}  // namespace
}  // namespace cgw::calib
