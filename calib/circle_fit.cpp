#include "calib/circle_fit.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "calib/normal_equations.hpp"

namespace cgw::calib {

namespace {

double rms_radial(std::span<const Eigen::Vector2d> pts, const Eigen::Vector2d& c, double r) {
  double s = 0.0;
  for (const auto& p : pts) {
    const double d = (p - c).norm() - r;
    s += d * d;
  }
  return std::sqrt(s / static_cast<double>(pts.size()));
}

}  // namespace

std::optional<CircleFit> fit_circle(std::span<const Eigen::Vector2d> points) noexcept {
  if (points.size() < 3) return std::nullopt;
  // Work about the centroid, scaled to unit spread, so the normal equations are well scaled.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points)
    mean += p;
  mean /= static_cast<double>(points.size());
  double spread = 0.0;
  for (const auto& p : points)
    spread = std::max(spread, (p - mean).norm());
  if (!(spread > 0.0)) return std::nullopt;

  // Kasa: x^2 + y^2 + D x + E y + F = 0, linear least squares.
  NormalEquations3 kasa;
  for (const auto& p : points) {
    const Eigen::Vector2d q = (p - mean) / spread;
    kasa.add(q.x(), q.y(), 1.0, -q.squaredNorm());
  }
  const Eigen::Matrix3d ata = kasa.a();
  const Eigen::Vector3d atb = kasa.b();
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d def = ldlt.solve(atb);
  Eigen::Vector2d c(-def(0) / 2.0, -def(1) / 2.0);
  const double r2 = c.squaredNorm() - def(2);
  if (!(r2 > 0.0) || !std::isfinite(r2) || ata.determinant() < 1e-12 * ata.trace()) {
    return std::nullopt;
  }
  double r = std::sqrt(r2);

  // Gauss-Newton on d_i = |q_i - c| - r.
  for (int it = 0; it < 20; ++it) {
    NormalEquations3 gn;
    for (const auto& p : points) {
      const Eigen::Vector2d q = (p - mean) / spread;
      const Eigen::Vector2d diff = q - c;
      const double len = diff.norm();
      if (!(len > 0.0)) continue;
      gn.add(-diff.x() / len, -diff.y() / len, -1.0, len - r);
    }
    const Eigen::Vector3d step = gn.a().ldlt().solve(-gn.b());
    if (!step.allFinite()) break;
    c += step.head<2>();
    r += step(2);
    // Coordinates are scaled to unit spread: a 1e-10 step is far below any noise the data carry
    // (noise-free data converge to rounding in the first steps anyway).
    if (step.norm() < 1e-10) break;
  }
  if (!(r > 0.0) || !c.allFinite()) return std::nullopt;

  CircleFit fit;
  fit.centre = mean + spread * c;
  fit.radius = spread * r;
  fit.residual_rms = rms_radial(points, fit.centre, fit.radius);
  return fit;
}

}  // namespace cgw::calib
