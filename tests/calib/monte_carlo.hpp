// Test helper: run an estimator over noisy swings with different seeds and compare the spread of
// its errors with the mean 1-sigma it reports.
#pragma once

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "calib/units.hpp"
#include "tests/calib/swing_simulator.hpp"

namespace cgw::calib::test {

struct AnglesWithSigma {
  Misalignment m;
  double sigma_alpha_rad = 0.0;
  double sigma_beta_rad = 0.0;
};

struct MonteCarlo {
  double spread_alpha = 0.0, spread_beta = 0.0;  // empirical standard deviation, rad
  double mean_sigma_alpha = 0.0, mean_sigma_beta = 0.0;
  double mean_error_alpha = 0.0, mean_error_beta = 0.0;
};

template <typename Fit>
MonteCarlo monte_carlo(SwingSpec s, int trials, Fit fit) {
  std::vector<double> ea, eb;
  MonteCarlo mc;
  for (int t = 0; t < trials; ++t) {
    s.seed = 1000u + static_cast<unsigned>(t);
    const AnglesWithSigma r = fit(simulate_swing(s));
    ea.push_back(r.m.alpha_rad - s.mounting.alpha_rad);
    eb.push_back(r.m.beta_rad - s.mounting.beta_rad);
    mc.mean_sigma_alpha += r.sigma_alpha_rad / trials;
    mc.mean_sigma_beta += r.sigma_beta_rad / trials;
  }
  const auto mean = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v)
      m += x / static_cast<double>(v.size());
    return m;
  };
  const auto sd = [&mean](const std::vector<double>& v) {
    const double m = mean(v);
    double q = 0.0;
    for (double x : v)
      q += (x - m) * (x - m);
    return std::sqrt(q / static_cast<double>(v.size() - 1));
  };
  mc.spread_alpha = sd(ea);
  mc.spread_beta = sd(eb);
  mc.mean_error_alpha = mean(ea);
  mc.mean_error_beta = mean(eb);
  return mc;
}

// The criterion: the mean reported sigma and the empirical spread agree within 20 %.
inline void expect_within_20_percent(const MonteCarlo& mc, const char* label) {
  EXPECT_NEAR(mc.mean_sigma_alpha / mc.spread_alpha, 1.0, 0.2) << label;
  EXPECT_NEAR(mc.mean_sigma_beta / mc.spread_beta, 1.0, 0.2) << label;
  std::printf("%s: spread alpha %.5f deg, mean sigma %.5f deg; spread beta %.5f, sigma %.5f\n",
              label, rad_to_deg(mc.spread_alpha), rad_to_deg(mc.mean_sigma_alpha),
              rad_to_deg(mc.spread_beta), rad_to_deg(mc.mean_sigma_beta));
}

}  // namespace cgw::calib::test
