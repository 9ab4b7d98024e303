#include "calib/plane_fit.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "calib/normal_equations.hpp"

namespace cgw::calib {

Eigen::Vector3d PlaneFit::in_plane_u() const noexcept {
  return eigenvectors.col(2);
}

Eigen::Vector3d PlaneFit::in_plane_v() const noexcept {
  return normal.cross(in_plane_u());
}

void plane_angle_sigmas(const Eigen::Vector3d& normal, const Eigen::Vector3d& eigenvalues,
                        const Eigen::Matrix3d& eigenvectors, double noise_sigma,
                        double& sigma_alpha_rad, double& sigma_beta_rad) noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  const double var = noise_sigma * noise_sigma;
  for (int k = 1; k < 3; ++k) {
    const double gap = eigenvalues(k) - eigenvalues(0);
    if (!(gap > 0.0)) {
      sigma_alpha_rad = kInf;
      sigma_beta_rad = kInf;
      return;
    }
    const Eigen::Vector3d e = eigenvectors.col(k);
    cov += var * eigenvalues(k) / (gap * gap) * (e * e.transpose());
  }
  const Eigen::Vector3d n = normal.normalized();
  const double yz2 = n.y() * n.y() + n.z() * n.z();
  // d alpha = dn_x / sqrt(1 - n_x^2); d beta = (n_z dn_y - n_y dn_z) / (n_y^2 + n_z^2).
  const Eigen::Vector3d ja(1.0 / std::sqrt(yz2), 0.0, 0.0);
  const Eigen::Vector3d jb(0.0, n.z() / yz2, -n.y() / yz2);
  sigma_alpha_rad = std::sqrt(std::max(0.0, ja.dot(cov * ja)));
  sigma_beta_rad = std::sqrt(std::max(0.0, jb.dot(cov * jb)));
}

namespace {

std::optional<PlaneFit> fit_scatter(const Eigen::Matrix3d& scatter, const Eigen::Vector3d& mean,
                                    std::size_t count, std::size_t dof) noexcept {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter);
  if (es.info() != Eigen::Success) return std::nullopt;
  const double n = static_cast<double>(count);
  PlaneFit fit;
  fit.samples = count;
  fit.centroid = mean;
  fit.eigenvalues = es.eigenvalues().cwiseMax(0.0);
  fit.eigenvectors = es.eigenvectors();
  Eigen::Vector3d normal = fit.eigenvectors.col(0);
  if (normal.z() < 0.0) normal = -normal;
  fit.normal = normal.normalized();
  fit.residual_rms = std::sqrt(fit.eigenvalues(0) / n);
  fit.noise_sigma = dof > 0 ? std::sqrt(fit.eigenvalues(0) / static_cast<double>(dof)) : 0.0;
  fit.misalignment = misalignment_from_body_z(fit.normal);
  plane_angle_sigmas(fit.normal, fit.eigenvalues, fit.eigenvectors, fit.noise_sigma,
                     fit.sigma_alpha_rad, fit.sigma_beta_rad);
  return fit;
}

}  // namespace

std::optional<PlaneFit> fit_plane(std::span<const Eigen::Vector3d> points) noexcept {
  if (points.size() < 3) return std::nullopt;
  // Two passes: the scatter of centred points keeps its rounding relative to the swing's own
  // spread, not to the (possibly much larger) vertical field and hard iron.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points)
    mean += p;
  const double n = static_cast<double>(points.size());
  mean /= n;
  NormalEquations3 sums;
  for (const auto& p : points)
    sums.add(p.x() - mean.x(), p.y() - mean.y(), p.z() - mean.z());
  return fit_scatter(sums.a(), mean, points.size(), points.size() - 3);
}

void PlaneSums::add(const Eigen::Vector3d& p) noexcept {
  const Eigen::Vector3d d = p - origin;
  ++count;
  sum += d;
  sum_outer += d * d.transpose();
}

void PlaneSums::merge(const PlaneSums& other) noexcept {
  count += other.count;
  sum += other.sum;
  sum_outer += other.sum_outer;
}

Eigen::Vector3d PlaneSums::mean() const noexcept {
  return count == 0 ? origin : Eigen::Vector3d(origin + sum / static_cast<double>(count));
}

Eigen::Matrix3d PlaneSums::scatter() const noexcept {
  if (count == 0) return Eigen::Matrix3d::Zero();
  return sum_outer - sum * sum.transpose() / static_cast<double>(count);
}

std::optional<PlaneFit> fit_plane(const PlaneSums& sums) noexcept {
  if (sums.count < 3) return std::nullopt;
  return fit_scatter(sums.scatter(), sums.mean(), sums.count, sums.count - 3);
}

void PooledScatter::add_group(const PlaneSums& group) noexcept {
  if (group.count < 2) return;
  scatter += group.scatter();
  weighted_sum += group.mean() * static_cast<double>(group.count);
  count += group.count;
  ++groups;
}

void PooledScatter::merge(const PooledScatter& other) noexcept {
  scatter += other.scatter;
  weighted_sum += other.weighted_sum;
  count += other.count;
  groups += other.groups;
}

std::optional<PlaneFit> fit_plane(const PooledScatter& pooled) noexcept {
  if (pooled.count < pooled.groups + 3) return std::nullopt;
  return fit_scatter(pooled.scatter, pooled.weighted_sum / static_cast<double>(pooled.count),
                     pooled.count, pooled.count - pooled.groups - 2);
}

}  // namespace cgw::calib
