// Circle and ellipse fits, in-plane iron and the deviation coefficients derived from it.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "calib/circle_fit.hpp"
#include "calib/coverage.hpp"
#include "calib/deviation.hpp"
#include "calib/ellipse_fit.hpp"
#include "calib/in_plane_iron.hpp"
#include "calib/units.hpp"

namespace cgw::calib {
namespace {

std::vector<Eigen::Vector2d> ellipse_points(const Eigen::Vector2d& c, double a, double b,
                                            double phi, double from_deg, double span_deg, int n,
                                            double noise = 0.0, unsigned seed = 3) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < n; ++i) {
    const double t = deg_to_rad(from_deg + span_deg * i / n);
    const Eigen::Vector2d l(a * std::cos(t), b * std::sin(t));
    const Eigen::Vector2d p(c.x() + std::cos(phi) * l.x() - std::sin(phi) * l.y(),
                            c.y() + std::sin(phi) * l.x() + std::cos(phi) * l.y());
    out.push_back(p + noise * Eigen::Vector2d(g(rng), g(rng)));
  }
  return out;
}

TEST(CircleFit, ExactOnAShortNoiseFreeArc) {
  const auto pts = ellipse_points({120.0, -40.0}, 75.0, 75.0, 0.0, 10.0, 45.0, 50);
  const auto c = fit_circle(pts);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->centre.x(), 120.0, 1e-9);
  EXPECT_NEAR(c->centre.y(), -40.0, 1e-9);
  EXPECT_NEAR(c->radius, 75.0, 1e-9);
  EXPECT_LT(c->residual_rms, 1e-9);
}

TEST(CircleFit, GeometricRefinementRemovesTheAlgebraicBiasOnANoisyArc) {
  // Kasa's fit shrinks the radius on short noisy arcs; the geometric fit does not (on average).
  double mean_r = 0.0;
  for (unsigned seed = 0; seed < 50; ++seed) {
    const auto pts = ellipse_points({0.0, 0.0}, 100.0, 100.0, 0.0, 0.0, 90.0, 200, 3.0, seed);
    mean_r += fit_circle(pts)->radius / 50.0;
  }
  EXPECT_NEAR(mean_r, 100.0, 0.5);
}

TEST(CircleFit, RejectsCollinearPoints) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 10; ++i)
    pts.emplace_back(i, 2.0 * i);
  EXPECT_FALSE(fit_circle(pts).has_value());
}

TEST(Coverage, MeasuresGapsWithWrapAround) {
  std::vector<double> a;
  for (int d = 300; d < 420; d += 2)
    a.push_back(deg_to_rad(d));  // 300..418 across north
  const ArcCoverage c = measure_coverage(a, 10.0);
  EXPECT_NEAR(c.coverage_deg, 118.0, 1e-9);
  EXPECT_NEAR(c.largest_gap_deg, 242.0, 1e-9);
  EXPECT_EQ(measure_coverage({}, 10.0).coverage_deg, 0.0);
}

TEST(Coverage, TwoArcsCountSeparately) {
  std::vector<double> a;
  for (int d = 0; d <= 50; ++d)
    a.push_back(deg_to_rad(d));
  for (int d = 180; d <= 230; ++d)
    a.push_back(deg_to_rad(d));
  const ArcCoverage c = measure_coverage(a, 10.0);
  EXPECT_NEAR(c.coverage_deg, 100.0, 1e-9);
  EXPECT_NEAR(c.largest_gap_deg, 130.0, 1e-9);
}

TEST(EllipseFit, AlgebraicAndGeometricAreExactOnNoiseFreeData) {
  const auto pts = ellipse_points({30.0, -12.0}, 220.0, 170.0, deg_to_rad(25.0), 0.0, 360.0, 300);
  for (const auto& e : {fit_ellipse_algebraic(pts), fit_ellipse(pts)}) {
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->centre.x(), 30.0, 1e-8);
    EXPECT_NEAR(e->centre.y(), -12.0, 1e-8);
    EXPECT_NEAR(e->semi_major, 220.0, 1e-8);
    EXPECT_NEAR(e->semi_minor, 170.0, 1e-8);
    EXPECT_NEAR(rad_to_deg(e->angle_rad), 25.0, 1e-7);
  }
}

// The algebraic fit's eigen-decompositions are closed forms (a 2x2 symmetric one for the axes, a
// cubic for the 3x3 problem): every orientation, both signs of the cross term, near-circles and
// a 10:1 ellipse, on a short arc as well as a full turn, and far from the origin.
TEST(EllipseFit, AlgebraicFitIsExactAtEveryOrientationAndAspect) {
  for (double angle_deg = -85.0; angle_deg <= 90.0; angle_deg += 12.5) {
    for (const double minor : {219.0, 170.0, 60.0, 22.0}) {
      for (const double span_deg : {360.0, 120.0}) {
        SCOPED_TRACE(testing::Message()
                     << "angle " << angle_deg << " minor " << minor << " span " << span_deg);
        const Eigen::Vector2d c(-400.0, 250.0);
        const auto pts =
            ellipse_points(c, 220.0, minor, deg_to_rad(angle_deg), -30.0, span_deg, 200);
        const auto e = fit_ellipse_algebraic(pts);
        ASSERT_TRUE(e);
        EXPECT_NEAR(e->centre.x(), c.x(), 1e-6);
        EXPECT_NEAR(e->centre.y(), c.y(), 1e-6);
        EXPECT_NEAR(e->semi_major, 220.0, 1e-6);
        EXPECT_NEAR(e->semi_minor, minor, 1e-6);
        // In (-pi/2, pi/2], and an axis is the same modulo 180 degrees (at 90 rounding may give
        // -89.99999...). A near-circle's angle is poorly determined, so only checked otherwise.
        EXPECT_GT(e->angle_rad, -std::numbers::pi / 2.0);
        EXPECT_LE(e->angle_rad, std::numbers::pi / 2.0);
        if (minor < 200.0) {
          EXPECT_NEAR(std::remainder(rad_to_deg(e->angle_rad) - angle_deg, 180.0), 0.0, 1e-5);
        }
      }
    }
  }
}

TEST(EllipseFit, GeometricRefinementReducesTheOrthogonalResidualOnNoisyPartialData) {
  const auto pts =
      ellipse_points({0.0, 0.0}, 200.0, 150.0, deg_to_rad(-40.0), 20.0, 200.0, 300, 4.0, 11);
  const auto alg = fit_ellipse_algebraic(pts);
  const auto geo = fit_ellipse(pts);
  ASSERT_TRUE(alg && geo);
  EXPECT_GT(geo->iterations, 0);
  EXPECT_NEAR(geo->residual_rms, 4.0, 0.5);  // the noise, as it should be at the optimum
  EXPECT_NEAR(geo->semi_major, 200.0, 6.0);
  EXPECT_NEAR(geo->semi_minor, 150.0, 6.0);
}

TEST(EllipseFit, FitsACircleWithoutDegeneracy) {
  const auto pts = ellipse_points({5.0, 6.0}, 100.0, 100.0, 0.0, 0.0, 360.0, 100, 0.5);
  const auto e = fit_ellipse(pts);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->semi_major, 100.0, 0.5);
  EXPECT_NEAR(e->semi_minor, 100.0, 0.5);
}

TEST(InPlaneIron, CorrectionMapsTheEllipseOntoACircle) {
  const auto pts = ellipse_points({30.0, -12.0}, 220.0, 170.0, deg_to_rad(25.0), 0.0, 360.0, 300);
  const auto iron = fit_in_plane_iron(pts);
  ASSERT_TRUE(iron);
  const double r = std::sqrt(220.0 * 170.0);
  for (const auto& p : pts) {
    const Eigen::Vector3d h = apply_in_plane_iron(*iron, Eigen::Vector3d(p.x(), p.y(), 7.0));
    EXPECT_NEAR(h.head<2>().norm(), r, 1e-7);
    EXPECT_EQ(h.z(), 7.0);
  }
  EXPECT_LT((iron->soft_iron_correction - iron->soft_iron_correction.transpose()).norm(), 1e-12);
}

// In body x, y: the field at magnetic heading psi is R (cos psi, -sin psi).
std::vector<Eigen::Vector2d> swing_xy(const Eigen::Vector2d& hard, const Eigen::Matrix2d& soft,
                                      double r, int n) {
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < n; ++i) {
    const double psi = 2.0 * std::numbers::pi * i / n;
    out.push_back(hard + soft * Eigen::Vector2d(r * std::cos(psi), -r * std::sin(psi)));
  }
  return out;
}

TEST(Deviation, HardIronAlongXIsCoefficientB) {
  // Classic: a fore-aft hard-iron field c gives deviation ~ (c/H) sin h (coefficient B).
  const double h = 200.0, c = 3.49;  // c / H = 0.01745 rad = 1 deg
  const auto xy = swing_xy({c, 0.0}, Eigen::Matrix2d::Identity(), h, 360);
  const auto iron = fit_in_plane_iron(xy);
  ASSERT_TRUE(iron);
  const DeviationCoefficients d = deviation_coefficients(*iron, xy, {});
  EXPECT_NEAR(d.b_deg, 1.0, 0.01);
  EXPECT_NEAR(d.c_deg, 0.0, 1e-6);
  EXPECT_NEAR(d.d_deg, 0.0, 0.01);
  EXPECT_NEAR(d.e_deg, 0.0, 0.01);
  EXPECT_NEAR(d.peak_error_before_deg, 1.0, 0.01);
  EXPECT_LT(d.peak_error_after_deg, 1e-6);
  EXPECT_FALSE(d.a_deg.has_value());
}

TEST(Deviation, HardIronAlongYIsCoefficientCAndSoftIronIsDAndE) {
  const double h = 200.0;
  auto xy = swing_xy({0.0, -3.49}, Eigen::Matrix2d::Identity(), h, 360);
  auto d = deviation_coefficients(*fit_in_plane_iron(xy), xy, {});
  // A starboard (y < 0 is port) offset: at north the compass reads east of north.
  EXPECT_NEAR(std::abs(d.c_deg), 1.0, 0.01);
  EXPECT_NEAR(d.b_deg, 0.0, 1e-6);
  // Soft iron stretching x by 2 %: quadrantal deviation (E ~ 0, D ~ -0.57 deg).
  Eigen::Matrix2d soft = Eigen::Matrix2d::Identity();
  soft(0, 0) = 1.02;
  xy = swing_xy({0.0, 0.0}, soft, h, 360);
  d = deviation_coefficients(*fit_in_plane_iron(xy), xy, {});
  EXPECT_NEAR(d.b_deg, 0.0, 1e-6);
  EXPECT_NEAR(d.c_deg, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(d.d_deg), rad_to_deg(0.01), 0.01);
  EXPECT_NEAR(d.e_deg, 0.0, 0.01);
}

TEST(Deviation, ReferenceHeadingsGiveCoefficientA) {
  const double h = 200.0;
  const auto xy = swing_xy({3.0, -2.0}, Eigen::Matrix2d::Identity(), h, 360);
  std::vector<std::optional<double>> refs;
  for (int i = 0; i < 360; ++i)
    refs.push_back(std::fmod(i + 2.5, 360.0));  // 2.5 deg yaw offset
  const DeviationCoefficients d = deviation_coefficients(*fit_in_plane_iron(xy), xy, refs);
  ASSERT_TRUE(d.a_deg.has_value());
  EXPECT_NEAR(*d.a_deg, 2.5, 0.01);
}

}  // namespace
}  // namespace cgw::calib
