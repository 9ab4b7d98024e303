// Total-least-squares plane through sensor-frame field samples: the plane normal is the
// eigenvector of the smallest eigenvalue of the centred scatter matrix. During a swing about
// body z every m_s lies on n . m_s = const with n = body z in the sensor frame
// (docs/conventions.md), whatever the rotation speed, arc or hard-iron offset, so this one step
// is the exact misalignment estimate on noise-free data, and the orthogonal-regression estimate
// on noisy data. Units: the input's; angles radians.
#pragma once

#include <cstddef>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "calib/misalignment.hpp"

namespace cgw::calib {

struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, oriented with n_z >= 0
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();       // of the scatter, ascending
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity();  // columns, as eigenvalues
  double residual_rms = 0.0;  // out-of-plane RMS, sqrt(lambda_min / N)
  double noise_sigma = 0.0;   // per-axis noise estimate, sqrt(lambda_min / (N - 3))
  Misalignment misalignment;  // from the normal
  double sigma_alpha_rad = 0.0;
  double sigma_beta_rad = 0.0;
  std::size_t samples = 0;

  // In-plane orthonormal basis (u, v) with (u, v, normal) right-handed; u along the largest
  // in-plane spread.
  Eigen::Vector3d in_plane_u() const noexcept;
  Eigen::Vector3d in_plane_v() const noexcept;
};

// nullopt for fewer than 3 points. Points must be finite.
std::optional<PlaneFit> fit_plane(std::span<const Eigen::Vector3d> points) noexcept;

// The plane fit's sufficient statistics, so that samples can be accumulated one by one and
// sets of them added or removed (the mount monitor's blocks of turning, calib/mount_monitor.hpp).
// Sums are taken about a fixed `origin` chosen by the caller near the data (the first sample):
// the scatter then keeps its rounding relative to the data's own spread.
struct PlaneSums {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();        // sum of (p - origin)
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();  // sum of (p - origin)(p - origin)^T

  void add(const Eigen::Vector3d& p) noexcept;
  // Adds another set's sums; both must share the origin.
  void merge(const PlaneSums& other) noexcept;
  Eigen::Vector3d mean() const noexcept;
  Eigen::Matrix3d scatter() const noexcept;  // centred
};

// The same fit as fit_plane() from accumulated sums. nullopt for fewer than 3 samples.
std::optional<PlaneFit> fit_plane(const PlaneSums& sums) noexcept;

// One normal shared by several groups of samples, each with its own offset along it: the sum of
// the groups' own centred scatters. A carrier turning on a tilted road turns about its own z
// axis, so each turn's samples lie on a plane with the normal n = M e_z, but the plane's offset
// (the vertical field seen through the road's tilt) changes from one turn to the next; pooling
// the turns' centred scatters keeps n and drops the offsets.
struct PooledScatter {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d weighted_sum = Eigen::Vector3d::Zero();  // of the samples (for a centroid)
  std::size_t count = 0;
  std::size_t groups = 0;

  void add_group(const PlaneSums& group) noexcept;  // groups of fewer than 2 samples are skipped
  void merge(const PooledScatter& other) noexcept;
};

// The shared normal; noise from the smallest eigenvalue over count - groups - 2 degrees of
// freedom. nullopt for fewer than 3 samples beyond one per group.
std::optional<PlaneFit> fit_plane(const PooledScatter& pooled) noexcept;

// 1-sigma uncertainties of (alpha, beta) for a normal estimated from a scatter with eigenvalues
// lambda (ascending) and eigenvectors e, given the per-axis noise sigma. First-order
// errors-in-variables perturbation of the smallest eigenvector:
//     cov(n) = sigma^2 * sum_{k=mid,max} lambda_k / (lambda_k - lambda_min)^2 e_k e_k^T,
// propagated through alpha = asin(n_x), beta = atan2(n_y, n_z). For N samples on a full circle
// of radius R this is sigma / (R sqrt(N/2)), the figure of docs/conventions.md.
void plane_angle_sigmas(const Eigen::Vector3d& normal, const Eigen::Vector3d& eigenvalues,
                        const Eigen::Matrix3d& eigenvectors, double noise_sigma,
                        double& sigma_alpha_rad, double& sigma_beta_rad) noexcept;

}  // namespace cgw::calib
