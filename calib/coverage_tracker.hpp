// Live coverage of a calibration swing, for the gateway's calibration session: fed one
// sensor-frame field sample at a time, it reports the swing angle covered, the largest gap and
// the sample count, so the session can show progress and finish at 360 degrees.
//
// How the angle is measured before the plane is known: until the running plane fit is
// determined (see CoverageTrackerOptions), a sample's angle is the azimuth of its sensor x-y
// projection about the origin (valid for a nominal mounting on a level swing). Once the running
// covariance has a clear smallest eigenvalue, the tracker fits the plane normal and the circle
// centre (algebraic circle fit in the plane) from all stored samples and re-bins every sample
// about that centre. It refits on a geometric schedule (every 25 % more samples), so the cost
// is amortised O(1) per sample. Angles are binned at 1 degree; a run of empty bins wider than
// max_contiguous_gap_deg counts as uncovered, as in the offline estimator.
#pragma once

#include <bitset>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "calib/estimator_options.hpp"

namespace cgw::calib {

struct CoverageTrackerOptions {
  double max_contiguous_gap_deg = kMaxContiguousGapDeg;
  std::size_t min_samples_for_plane = 10;
  double min_eigen_gap = 25.0;  // plane known when lambda_mid > min_eigen_gap * lambda_min
  std::size_t max_stored_samples = 20000;  // beyond this the frame is frozen (no more refits)
};

struct CoverageStatus {
  double coverage_deg = 0.0;  // [0, 360]
  double largest_gap_deg = 360.0;
  std::size_t samples = 0;
  bool plane_known = false;  // false: angles are provisional sensor x-y azimuths
};

class CoverageTracker {
 public:
  explicit CoverageTracker(const CoverageTrackerOptions& opts = {});

  // Non-finite samples are ignored (not counted).
  void add(const Eigen::Vector3d& field_sensor);
  CoverageStatus status() const noexcept;
  void reset();

 private:
  bool refit();  // true when the frame was refitted and every stored sample re-binned
  void bin(const Eigen::Vector3d& field_sensor) noexcept;

  CoverageTrackerOptions opts_;
  std::vector<Eigen::Vector3d> stored_;
  std::size_t count_ = 0;
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter_ = Eigen::Matrix3d::Zero();  // Welford running scatter
  std::size_t next_refit_ = 0;
  bool plane_known_ = false;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_ = Eigen::Vector3d::UnitX();  // in-plane basis
  Eigen::Vector3d v_ = Eigen::Vector3d::UnitY();
  std::bitset<360> bins_;
};

}  // namespace cgw::calib
