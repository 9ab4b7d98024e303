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
  const Eigen::Matrix3d scatter = sums.a();

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter);
  if (es.info() != Eigen::Success) return std::nullopt;

  PlaneFit fit;
  fit.samples = points.size();
  fit.centroid = mean;
  fit.eigenvalues = es.eigenvalues().cwiseMax(0.0);
  fit.eigenvectors = es.eigenvectors();
  Eigen::Vector3d normal = fit.eigenvectors.col(0);
  if (normal.z() < 0.0) normal = -normal;
  fit.normal = normal.normalized();
  fit.residual_rms = std::sqrt(fit.eigenvalues(0) / n);
  fit.noise_sigma = points.size() > 3 ? std::sqrt(fit.eigenvalues(0) / (n - 3.0)) : 0.0;
  fit.misalignment = misalignment_from_body_z(fit.normal);
  plane_angle_sigmas(fit.normal, fit.eigenvalues, fit.eigenvectors, fit.noise_sigma,
                     fit.sigma_alpha_rad, fit.sigma_beta_rad);
  return fit;
}

}  // namespace cgw::calib
