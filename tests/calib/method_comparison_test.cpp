// paper vs plane on the noise-free cases of issue 3 ("Must show"): the plane fit recovers the
// mounting to 1e-9 deg on every one; the paper method's error is measured and printed as the
// markdown table of docs/calibration.md (run this test binary to regenerate it).
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "calib/paper_method.hpp"
#include "calib/plane_fit.hpp"
#include "calib/units.hpp"
#include "tests/calib/swing_simulator.hpp"

namespace cgw::calib {
namespace {

struct Case {
  std::string name;
  test::SwingSpec spec;
  bool random_angles = false;  // 100 draws of alpha, beta in +-20 deg; report the worst
};

double error_deg(const Misalignment& got, const Misalignment& want) {
  return rad_to_deg(
      std::max(std::abs(got.alpha_rad - want.alpha_rad), std::abs(got.beta_rad - want.beta_rad)));
}

std::vector<Case> cases() {
  const auto base = [] { return test::paper_simulation_spec(); };
  std::vector<Case> out;
  out.push_back({"paper's simulation: full uniform circle, 5/10 deg", base()});
  {
    auto s = base();
    s.uneven_speed = true;
    out.push_back({"full circle, uneven turn rate (x20)", s});
  }
  {
    auto s = base();
    s.hard_iron_body = Eigen::Vector3d(15.0, -12.0, 8.0);
    out.push_back({"full circle, hard iron (0.5 R, -0.4 R, 0.3 R)", s});
  }
  for (double span : {200.0, 120.0, 90.0, 60.0}) {
    auto s = base();
    s.span_deg = span;
    out.push_back({std::to_string(static_cast<int>(span)) + " deg arc starting north", s});
  }
  {
    auto s = base();
    s.span_deg = 90.0;
    s.uneven_speed = true;
    s.hard_iron_body = Eigen::Vector3d(-20.0, 9.0, 3.0);
    out.push_back({"90 deg arc, uneven rate, hard iron", s});
  }
  {
    auto s = base();
    s.radius = 5.0;
    s.axial = 60.0;
    out.push_back({"weak horizontal field (H 5, V 60), full circle", s});
  }
  {
    auto s = base();
    s.axial = -40.0;
    s.span_deg = 120.0;
    out.push_back({"southern hemisphere (V -40), 120 deg arc", s});
  }
  {
    auto s = base();
    out.push_back({"random alpha, beta in +-20 deg, full circle (worst of 100)", s, true});
    s.span_deg = 60.0;
    s.uneven_speed = true;
    s.hard_iron_body = Eigen::Vector3d(25.0, 25.0, -10.0);
    out.push_back({"random alpha, beta, 60 deg arc, uneven, hard iron (worst of 100)", s, true});
  }
  return out;
}

TEST(MethodComparison, PlaneIsExactWhereThePaperMethodIsNot) {
  std::printf("\n| case | paper, 2 iterations | paper, 20 iterations | plane (one step) |\n");
  std::printf("|---|---|---|---|\n");
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> angle(-20.0, 20.0);
  for (const Case& c : cases()) {
    double p2 = 0.0, p20 = 0.0, pl = 0.0;
    const int draws = c.random_angles ? 100 : 1;
    for (int k = 0; k < draws; ++k) {
      test::SwingSpec s = c.spec;
      if (c.random_angles) s.mounting = {deg_to_rad(angle(rng)), deg_to_rad(angle(rng))};
      const auto pts = test::fields_of(test::simulate_swing(s));
      p2 = std::max(p2, error_deg(fit_paper(pts, 2, 0.0).misalignment, s.mounting));
      p20 = std::max(p20, error_deg(fit_paper(pts, 20, 0.0).misalignment, s.mounting));
      pl = std::max(pl, error_deg(fit_plane(pts)->misalignment, s.mounting));
    }
    EXPECT_LT(pl, 1e-9) << c.name;
    std::printf("| %s | %.4g deg | %.4g deg | %.1e deg |\n", c.name.c_str(), p2, p20, pl);
  }
}

}  // namespace
}  // namespace cgw::calib
