#include "calib/deviation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "calib/attitude.hpp"
#include "calib/units.hpp"

namespace cgw::calib {

namespace {

constexpr int kModelPoints = 720;
constexpr int kResidualHarmonics = 4;

double level_heading_rad(const Eigen::Vector2d& xy) noexcept {
  return std::atan2(-xy.y(), xy.x());
}

double wrap_pi(double a) noexcept {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

}  // namespace

double deviation_at_deg(const DeviationCoefficients& d, double compass_heading_deg) noexcept {
  const double h = deg_to_rad(compass_heading_deg);
  return d.a_deg.value_or(0.0) + d.b_deg * std::sin(h) + d.c_deg * std::cos(h) +
         d.d_deg * std::sin(2.0 * h) + d.e_deg * std::cos(2.0 * h);
}

DeviationCoefficients deviation_coefficients(
    const InPlaneIron& iron, std::span<const Eigen::Vector2d> body_xy,
    std::span<const std::optional<double>> ref_heading_magnetic_deg) {
  DeviationCoefficients out;
  const double r = std::sqrt(iron.semi_major * iron.semi_minor);
  const Eigen::Matrix2d distort = iron.soft_iron_correction.inverse();

  // The model: a carrier at magnetic heading psi measures c + W^-1 r (cos psi, -sin psi).
  Eigen::Matrix<double, 5, 5> ata = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> atb = Eigen::Matrix<double, 5, 1>::Zero();
  std::vector<std::pair<double, double>> curve;  // (compass heading, deviation), radians
  curve.reserve(kModelPoints);
  for (int k = 0; k < kModelPoints; ++k) {
    const double psi = 2.0 * std::numbers::pi * k / kModelPoints;
    const Eigen::Vector2d p =
        iron.hard_iron_body_xy + distort * Eigen::Vector2d(r * std::cos(psi), -r * std::sin(psi));
    const double h = level_heading_rad(p);
    const double dev = wrap_pi(psi - h);
    curve.emplace_back(h, dev);
    Eigen::Matrix<double, 5, 1> row;
    row << 1.0, std::sin(h), std::cos(h), std::sin(2.0 * h), std::cos(2.0 * h);
    ata += row * row.transpose();
    atb += row * dev;
  }
  const Eigen::Matrix<double, 5, 1> coef = ata.ldlt().solve(atb);
  out.b_deg = rad_to_deg(coef(1));
  out.c_deg = rad_to_deg(coef(2));
  out.d_deg = rad_to_deg(coef(3));
  out.e_deg = rad_to_deg(coef(4));
  double peak = 0.0;
  for (const auto& [h, dev] : curve)
    peak = std::max(peak, std::abs(wrap_pi(dev - coef(0))));
  out.peak_error_before_deg = rad_to_deg(peak);

  // What remains after the correction: harmonics 1..4 of the corrected radial residual.
  constexpr int kCols = 1 + 2 * kResidualHarmonics;
  using Row = Eigen::Matrix<double, kCols, 1>;
  Eigen::Matrix<double, kCols, kCols> hth = Eigen::Matrix<double, kCols, kCols>::Zero();
  Row htr = Row::Zero();
  double rr = 0.0;
  std::vector<std::pair<Row, double>> rows;
  rows.reserve(body_xy.size());
  for (const auto& p : body_xy) {
    const Eigen::Vector2d h = iron.soft_iron_correction * (p - iron.hard_iron_body_xy);
    const double th = std::atan2(h.y(), h.x());
    const double rho = h.norm() - r;
    Row row;
    row(0) = 1.0;
    for (int k = 1; k <= kResidualHarmonics; ++k) {
      row(2 * k - 1) = std::cos(k * th);
      row(2 * k) = std::sin(k * th);
    }
    hth += row * row.transpose();
    htr += row * rho;
    rr += rho * rho;
  }
  if (body_xy.size() > static_cast<std::size_t>(2 * kCols) && r > 0.0) {
    const Row a = hth.ldlt().solve(htr);
    double amp = 0.0;
    for (int k = 1; k <= kResidualHarmonics; ++k)
      amp += std::hypot(a(2 * k - 1), a(2 * k));
    const double n = static_cast<double>(body_xy.size());
    const double rest = std::max(0.0, rr - a.dot(htr)) / (n - kCols);
    const double centre_sigma = std::sqrt(rest) * std::sqrt(2.0 / n);
    out.peak_error_after_deg = rad_to_deg((amp + 3.0 * centre_sigma) / r);
  }

  // A from reference headings: mean of (reference - compass heading - B..E curve).
  double s = 0.0, c = 0.0;
  std::size_t refs = 0;
  for (std::size_t i = 0; i < ref_heading_magnetic_deg.size() && i < body_xy.size(); ++i) {
    if (!ref_heading_magnetic_deg[i]) continue;
    const double h = rad_to_deg(level_heading_rad(body_xy[i]));
    const double resid =
        deg_to_rad(*ref_heading_magnetic_deg[i] - h - deviation_at_deg(out, wrap_360(h)));
    s += std::sin(resid);
    c += std::cos(resid);
    ++refs;
  }
  if (refs > 0) out.a_deg = rad_to_deg(std::atan2(s, c));
  return out;
}

}  // namespace cgw::calib
