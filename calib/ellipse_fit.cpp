#include "calib/ellipse_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Dense>

namespace cgw::calib {

namespace {

struct Normalisation {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double scale = 1.0;
};

Normalisation normalisation(std::span<const Eigen::Vector2d> points) noexcept {
  Normalisation n;
  for (const auto& p : points)
    n.mean += p;
  n.mean /= static_cast<double>(points.size());
  double s = 0.0;
  for (const auto& p : points)
    s += (p - n.mean).squaredNorm();
  n.scale = std::sqrt(s / static_cast<double>(points.size()));
  return n;
}

struct NormalisedPoints {
  Normalisation nz;
  std::vector<Eigen::Vector2d> q;  // (p - mean) / scale
};

// nullopt for fewer than 5 points (an ellipse has five parameters) or no spread.
std::optional<NormalisedPoints> normalise(std::span<const Eigen::Vector2d> points) {
  if (points.size() < 5) return std::nullopt;
  NormalisedPoints n{normalisation(points), {}};
  if (!(n.nz.scale > 0.0)) return std::nullopt;
  n.q.reserve(points.size());
  for (const auto& p : points)
    n.q.emplace_back((p - n.nz.mean) / n.nz.scale);
  return n;
}

void denormalise(EllipseFit& e, const Normalisation& nz) noexcept {
  e.centre = nz.mean + nz.scale * e.centre;
  e.semi_major *= nz.scale;
  e.semi_minor *= nz.scale;
}

// Keep a >= b and the angle in (-pi/2, pi/2].
void canonicalise(EllipseFit& e) noexcept {
  constexpr double kPi = std::numbers::pi;
  if (e.semi_minor > e.semi_major) {
    std::swap(e.semi_minor, e.semi_major);
    e.angle_rad += kPi / 2.0;
  }
  e.angle_rad = std::remainder(e.angle_rad, kPi);
  if (e.angle_rad <= -kPi / 2.0) e.angle_rad += kPi;
}

// The eigen-decompositions below are closed forms, not Eigen's iterative solvers: the problems are
// 2x2 symmetric and 3x3 with real eigenvalues, and EigenSolver<Matrix3d> with
// SelfAdjointEigenSolver<Matrix2d> made this file the slowest of the build (53.6 CPU-s with
// UBSan, about 41 of them instantiating the two solvers), compiled again in each of CI's trees.

// Eigenvalues (ascending) of the symmetric [a b; b c], and the angle of the eigenvector of the
// smaller one.
struct SymmetricEigen2 {
  double lower = 0.0, upper = 0.0;
  double lower_angle_rad = 0.0;  // direction of the eigenvector of `lower` (modulo pi)
};

SymmetricEigen2 symmetric_eigen2(double a, double b, double c) noexcept {
  const double mean = (a + c) / 2.0;
  const double radius = std::hypot((a - c) / 2.0, b);
  const double det = a * c - b * b;
  SymmetricEigen2 r;
  // The root of the larger magnitude directly, the other from the determinant: no cancellation.
  if (mean >= 0.0) {
    r.upper = mean + radius;
    r.lower = r.upper != 0.0 ? det / r.upper : 0.0;
  } else {
    r.lower = mean - radius;
    r.upper = det / r.lower;
  }
  // The eigenvector of the upper eigenvalue is at atan2(2b, a - c) / 2; the lower's is normal.
  r.lower_angle_rad = std::atan2(2.0 * b, a - c) / 2.0 + std::numbers::pi / 2.0;
  return r;
}

// The real eigenvalues of a 3x3 matrix whose eigenvalues are all real (the ellipse problem's
// C1^-1 * S: S is positive semi-definite, so its generalised eigenvalues are real), from the
// characteristic cubic by the trigonometric method. Rounding can make the discriminant slightly
// negative; the cosine's argument is clamped, which returns the nearest real triple.
std::array<double, 3> real_eigenvalues3(const Eigen::Matrix3d& m) noexcept {
  const double tr = m.trace();
  const double minors = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) -
                        m(0, 2) * m(2, 0) + m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
  const double det = m.determinant();
  // lambda = t + tr/3 turns lambda^3 - tr lambda^2 + minors lambda - det into t^3 + p t + q.
  const double shift = tr / 3.0;
  const double p = minors - tr * tr / 3.0;
  const double q = -2.0 * tr * tr * tr / 27.0 + tr * minors / 3.0 - det;
  if (!(p < 0.0)) return {shift, shift, shift};  // a triple root (p = 0) or rounding about it
  const double r = std::sqrt(-p / 3.0);
  const double arg = std::clamp(-q / (2.0 * r * r * r), -1.0, 1.0);
  const double phi = std::acos(arg) / 3.0;
  constexpr double kThird = 2.0 * std::numbers::pi / 3.0;
  return {shift + 2.0 * r * std::cos(phi), shift + 2.0 * r * std::cos(phi - kThird),
          shift + 2.0 * r * std::cos(phi + kThird)};
}

// A unit vector spanning the null space of (m - lambda I), lambda an eigenvalue: the longest
// cross product of two of its rows (each row is orthogonal to the eigenvector).
Eigen::Vector3d eigenvector3(const Eigen::Matrix3d& m, double lambda) noexcept {
  const Eigen::Matrix3d a = m - lambda * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d r0 = a.row(0).transpose(), r1 = a.row(1).transpose(),
                        r2 = a.row(2).transpose();
  Eigen::Vector3d best = r0.cross(r1);
  for (const Eigen::Vector3d& v : {r0.cross(r2), r1.cross(r2)}) {
    if (v.squaredNorm() > best.squaredNorm()) best = v;
  }
  const double n = best.norm();
  return n > 0.0 ? Eigen::Vector3d(best / n) : Eigen::Vector3d::Zero();
}

// Algebraic fit in normalised coordinates.
std::optional<EllipseFit> algebraic_normalised(const std::vector<Eigen::Vector2d>& q) noexcept {
  Eigen::Matrix3d s1 = Eigen::Matrix3d::Zero(), s2 = Eigen::Matrix3d::Zero(),
                  s3 = Eigen::Matrix3d::Zero();
  for (const auto& p : q) {
    const Eigen::Vector3d d1(p.x() * p.x(), p.x() * p.y(), p.y() * p.y());
    const Eigen::Vector3d d2(p.x(), p.y(), 1.0);
    s1 += d1 * d1.transpose();
    s2 += d1 * d2.transpose();
    s3 += d2 * d2.transpose();
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu3(s3);
  if (!lu3.isInvertible()) return std::nullopt;
  const Eigen::Matrix3d t = -lu3.solve(s2.transpose());
  const Eigen::Matrix3d m = s1 + s2 * t;
  // Premultiply by the inverse of the constraint matrix C1 = [0 0 2; 0 -1 0; 2 0 0].
  Eigen::Matrix3d mc;
  mc.row(0) = m.row(2) / 2.0;
  mc.row(1) = -m.row(1);
  mc.row(2) = m.row(0) / 2.0;
  if (!mc.allFinite()) return std::nullopt;
  Eigen::Vector3d a1 = Eigen::Vector3d::Zero();
  double best = 0.0;
  for (const double lambda : real_eigenvalues3(mc)) {
    const Eigen::Vector3d v = eigenvector3(mc, lambda);
    const double cond = 4.0 * v(0) * v(2) - v(1) * v(1);
    if (cond > best) {
      best = cond;
      a1 = v;
    }
  }
  if (!(best > 0.0)) return std::nullopt;
  const Eigen::Vector3d a2 = t * a1;
  const double A = a1(0), B = a1(1), C = a1(2), D = a2(0), E = a2(1), F = a2(2);

  Eigen::Matrix2d h;
  h << 2.0 * A, B, B, 2.0 * C;
  const Eigen::Vector2d c = h.ldlt().solve(Eigen::Vector2d(-D, -E));
  const double f0 = F + (D * c.x() + E * c.y()) / 2.0;
  // The quadratic form [A B/2; B/2 C]: its smaller eigenvalue belongs to the major axis.
  const SymmetricEigen2 qs = symmetric_eigen2(A, B / 2.0, C);
  if (!(qs.lower * -f0 > 0.0) || !(qs.upper * -f0 > 0.0)) return std::nullopt;
  EllipseFit e;
  e.centre = c;
  e.semi_major = std::sqrt(-f0 / qs.lower);
  e.semi_minor = std::sqrt(-f0 / qs.upper);
  e.angle_rad = qs.lower_angle_rad;
  if (!e.centre.allFinite() || !std::isfinite(e.semi_major) || !std::isfinite(e.semi_minor)) {
    return std::nullopt;
  }
  canonicalise(e);
  return e;
}

struct Foot {
  Eigen::Vector2d point;
  Eigen::Vector2d dt;  // d point / d t
};

// The point at parameter t and its derivative; (c, s) = cos, sin of the axis angle and
// (ct, st) = cos, sin of t, passed in so each is computed once per point.
Foot foot(const EllipseFit& e, double c, double s, double ct, double st) noexcept {
  const double lx = e.semi_major * ct, ly = e.semi_minor * st;
  Foot f;
  f.point = e.centre + Eigen::Vector2d(c * lx - s * ly, s * lx + c * ly);
  const double dx = -e.semi_major * st, dy = e.semi_minor * ct;
  f.dt = Eigen::Vector2d(c * dx - s * dy, s * dx + c * dy);
  return f;
}

double cost_of(const EllipseFit& e, const std::vector<Eigen::Vector2d>& q,
               const std::vector<double>& t) noexcept {
  const double c = std::cos(e.angle_rad), s = std::sin(e.angle_rad);
  double cost = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    cost += (q[i] - foot(e, c, s, std::cos(t[i]), std::sin(t[i])).point).squaredNorm();
  }
  return cost;
}

// Levenberg-Marquardt over (cx, cy, a, b, phi, t_1..t_N), t eliminated by the Schur complement.
// Returns the final sum of squared orthogonal distances.
double refine(EllipseFit& e, const std::vector<Eigen::Vector2d>& q, int max_iterations) {
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  using Mat5 = Eigen::Matrix<double, 5, 5>;
  const std::size_t n = q.size();
  std::vector<double> t(n);
  {
    const double c = std::cos(e.angle_rad), s = std::sin(e.angle_rad);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d d = q[i] - e.centre;
      const double lx = c * d.x() + s * d.y(), ly = -s * d.x() + c * d.y();
      t[i] = std::atan2(ly / e.semi_minor, lx / e.semi_major);
    }
  }
  double cost = cost_of(e, q, t);
  double lambda = 1e-3;
  std::vector<double> t_new(n), vi(n), rt(n);
  std::vector<Vec5> wi(n);
  for (int it = 0; it < max_iterations && cost > 0.0; ++it) {
    Mat5 u = Mat5::Zero();
    Vec5 g = Vec5::Zero();
    // The Schur terms sum_i w_i w_i^T / v_i and sum_i w_i r_i / v_i; damping scales every v_i
    // by (1 + lambda), so they are computed once per iteration, not once per damping try.
    Mat5 schur = Mat5::Zero();
    Vec5 schur_g = Vec5::Zero();
    const double c = std::cos(e.angle_rad), s = std::sin(e.angle_rad);
    for (std::size_t i = 0; i < n; ++i) {
      const double ct = std::cos(t[i]), st = std::sin(t[i]);
      const Foot f = foot(e, c, s, ct, st);
      const Eigen::Vector2d r = q[i] - f.point;
      // d point / d (cx, cy, a, b, phi)
      Eigen::Matrix<double, 2, 5> jg;
      const double lx = e.semi_major * ct, ly = e.semi_minor * st;
      jg << 1.0, 0.0, c * ct, -s * st, -s * lx - c * ly,  //
          0.0, 1.0, s * ct, c * st, c * lx - s * ly;
      u += jg.transpose() * jg;
      g += jg.transpose() * r;
      wi[i] = jg.transpose() * f.dt;
      vi[i] = f.dt.squaredNorm() + 1e-300;
      rt[i] = f.dt.dot(r);
      schur += wi[i] * wi[i].transpose() / vi[i];
      schur_g += wi[i] * (rt[i] / vi[i]);
    }
    bool accepted = false;
    for (int tries = 0; tries < 10 && !accepted; ++tries) {
      Mat5 a = u - schur / (1.0 + lambda);
      const Vec5 b = g - schur_g / (1.0 + lambda);
      const double floor = 1e-12 * u.trace() / 5.0;
      for (int k = 0; k < 5; ++k)
        a(k, k) += lambda * (u(k, k) + floor) + floor;
      const Vec5 dg = a.ldlt().solve(b);
      if (!dg.allFinite()) {
        lambda *= 10.0;
        continue;
      }
      for (std::size_t i = 0; i < n; ++i) {
        t_new[i] = t[i] + (rt[i] - wi[i].dot(dg)) / (vi[i] * (1.0 + lambda));
      }
      EllipseFit trial = e;
      trial.centre += dg.head<2>();
      trial.semi_major += dg(2);
      trial.semi_minor += dg(3);
      trial.angle_rad += dg(4);
      if (!(trial.semi_major > 0.0) || !(trial.semi_minor > 0.0)) {
        lambda *= 10.0;
        continue;
      }
      const double trial_cost = cost_of(trial, q, t_new);
      if (trial_cost <= cost) {
        const double gain = cost - trial_cost;
        e = trial;
        t.swap(t_new);
        cost = trial_cost;
        lambda = std::max(lambda / 10.0, 1e-12);
        accepted = true;
        ++e.iterations;
        // Converged: the cost no longer moves, or the step is below rounding of unit-scale data.
        if (gain <= 1e-12 * cost || dg.norm() < 1e-12) return cost;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) return cost;
  }
  return cost;
}

}  // namespace

std::optional<EllipseFit> fit_ellipse_algebraic(std::span<const Eigen::Vector2d> points) {
  const auto n = normalise(points);
  if (!n) return std::nullopt;
  auto e = algebraic_normalised(n->q);
  if (!e) return std::nullopt;
  denormalise(*e, n->nz);
  double s = 0.0;
  const double c = std::cos(e->angle_rad), sn = std::sin(e->angle_rad);
  for (const auto& p : points) {
    const Eigen::Vector2d d = p - e->centre;
    const double lx = (c * d.x() + sn * d.y()) / e->semi_major;
    const double ly = (-sn * d.x() + c * d.y()) / e->semi_minor;
    // First-order distance to the ellipse, for the report only.
    const double r = std::hypot(lx, ly);
    s += std::pow((r - 1.0) * std::min(e->semi_major, e->semi_minor), 2);
  }
  e->residual_rms = std::sqrt(s / static_cast<double>(points.size()));
  return e;
}

std::optional<EllipseFit> fit_ellipse(std::span<const Eigen::Vector2d> points, int max_iterations) {
  const auto n = normalise(points);
  if (!n) return std::nullopt;
  auto e = algebraic_normalised(n->q);
  if (!e) return std::nullopt;
  const double cost = refine(*e, n->q, max_iterations);
  canonicalise(*e);
  denormalise(*e, n->nz);
  e->residual_rms = n->nz.scale * std::sqrt(cost / static_cast<double>(n->q.size()));
  return e;
}

}  // namespace cgw::calib
