#include "calib/coverage_tracker.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "calib/circle_fit.hpp"
#include "calib/swing_geometry.hpp"
#include "calib/units.hpp"

namespace cgw::calib {

namespace {
constexpr std::size_t kBins = 360;
}

CoverageTracker::CoverageTracker(const CoverageTrackerOptions& opts) : opts_(opts) {}

void CoverageTracker::reset() {
  *this = CoverageTracker(opts_);
}

void CoverageTracker::add(const Eigen::Vector3d& field_sensor) {
  if (!field_sensor.allFinite()) return;
  ++count_;
  // Welford update of the running mean and scatter: O(1), numerically stable.
  const Eigen::Vector3d delta = field_sensor - mean_;
  mean_ += delta / static_cast<double>(count_);
  scatter_ += delta * (field_sensor - mean_).transpose();
  if (stored_.size() < opts_.max_stored_samples) stored_.push_back(field_sensor);

  if (count_ >= opts_.min_samples_for_plane && count_ >= next_refit_ &&
      stored_.size() < opts_.max_stored_samples && refit()) {
    return;  // refit() re-binned every stored sample, this one included
  }
  bin(field_sensor);
}

bool CoverageTracker::refit() {
  // Geometric schedule: the next refit after 25 % more samples keeps the total work O(N).
  next_refit_ = count_ + std::max<std::size_t>(4, count_ / 4);
  const Eigen::Matrix3d sym = (scatter_ + scatter_.transpose()) / 2.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(sym);
  if (es.info() != Eigen::Success) return false;
  const Eigen::Vector3d lambda = es.eigenvalues();
  if (!(lambda(1) > opts_.min_eigen_gap * std::max(lambda(0), 0.0)) || !(lambda(1) > 0.0)) {
    return false;  // the plane is not determined yet (a short arc, or noise like its bulge)
  }
  Eigen::Vector3d n = es.eigenvectors().col(0);
  if (n.z() < 0.0) n = -n;
  const Eigen::Vector3d u = es.eigenvectors().col(2);
  const Eigen::Vector3d v = n.cross(u);
  const auto uv = project_to_plane(stored_, mean_, u, v);
  const auto circle = fit_circle(uv);
  if (!circle) return false;
  plane_known_ = true;
  u_ = u;
  v_ = v;
  centre_ = mean_ + circle->centre.x() * u + circle->centre.y() * v;
  bins_.reset();
  for (const auto& p : stored_)
    bin(p);
  return true;
}

void CoverageTracker::bin(const Eigen::Vector3d& field_sensor) noexcept {
  // Provisional (plane unknown): u = x, v = y, centre = origin, i.e. the sensor x-y azimuth.
  const Eigen::Vector3d d = field_sensor - centre_;
  double deg = rad_to_deg(std::atan2(d.dot(v_), d.dot(u_)));
  if (deg < 0.0) deg += 360.0;
  const auto idx = static_cast<std::size_t>(deg) % kBins;
  bins_.set(idx);
}

CoverageStatus CoverageTracker::status() const noexcept {
  CoverageStatus s;
  s.samples = count_;
  s.plane_known = plane_known_;
  if (bins_.none()) return s;
  // Gaps between occupied 1-degree bins (bin centres), wrapping around.
  std::size_t first = 0;
  while (!bins_.test(first))
    ++first;
  double uncovered = 0.0, largest = 0.0;
  std::size_t prev = first;
  for (std::size_t k = 1; k <= kBins; ++k) {
    const std::size_t idx = (first + k) % kBins;
    if (!bins_.test(idx)) continue;
    const double gap = static_cast<double>(
        (idx + kBins - prev) % kBins == 0 ? kBins : (idx + kBins - prev) % kBins);
    largest = std::max(largest, gap);
    if (gap > opts_.max_contiguous_gap_deg) uncovered += gap;
    prev = idx;
    if (idx == first) break;
  }
  s.largest_gap_deg = std::min(largest, 360.0);
  s.coverage_deg = std::clamp(360.0 - uncovered, 0.0, 360.0);
  return s;
}

}  // namespace cgw::calib
