// Options of the misalignment estimators (calib/estimate.hpp): which method, the paper method's
// iteration control, and the named thresholds behind every quality verdict. Angles in degrees
// here because they are user-facing settings (CLI flags, gateway configuration).
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace cgw::calib {

enum class Method {
  plane,  // one-step total-least-squares plane (default): exact for any angle, arc, hard iron
  paper,  // the seed paper's section 2.2: iterated OLS slopes of Z on X and Z on Y
};

// "plane" / "paper".
std::string_view to_string(Method m) noexcept;
std::optional<Method> method_from_string(std::string_view name) noexcept;

// Default thresholds; docs/calibration.md explains each.
inline constexpr std::size_t kMinSamples = 20;         // below: too_few_samples, rejected
inline constexpr double kGoodCoverageDeg = 300.0;      // below: insufficient_coverage, poor
inline constexpr double kMinCoverageDeg = 90.0;        // below: insufficient_coverage, rejected
inline constexpr double kMaxContiguousGapDeg = 10.0;   // a wider gap between samples is uncovered
inline constexpr double kMinRadiusRatio = 0.05;        // R / |field| below: parallel, rejected
inline constexpr double kPoorRadiusRatio = 0.15;       // R / |field| below: parallel, poor
inline constexpr double kNotPlanarNoiseRatio = 4.0;    // residual / sample noise: not_planar
inline constexpr double kNotPlanarMinRelative = 2e-3;  // ... and residual / R above this
inline constexpr double kMaxAngleDeg = 20.0;           // |alpha|,|beta| above: angles_out_of_range
inline constexpr double kAccelDisagreeDeg = 1.0;       // accel vs magnetic normal: accel_disagrees
inline constexpr double kMinIronCoverageDeg = 180.0;   // in-plane iron is fitted only above this
inline constexpr int kPaperMaxIterations = 20;
inline constexpr double kPaperToleranceDeg = 1e-6;

struct EstimatorThresholds {
  std::size_t min_samples = kMinSamples;
  double good_coverage_deg = kGoodCoverageDeg;
  double min_coverage_deg = kMinCoverageDeg;
  double max_contiguous_gap_deg = kMaxContiguousGapDeg;
  double min_radius_ratio = kMinRadiusRatio;
  double poor_radius_ratio = kPoorRadiusRatio;
  double not_planar_noise_ratio = kNotPlanarNoiseRatio;
  double not_planar_min_relative = kNotPlanarMinRelative;
  double accel_disagree_deg = kAccelDisagreeDeg;
  double min_iron_coverage_deg = kMinIronCoverageDeg;
};

struct EstimatorOptions {
  Method method = Method::plane;
  int max_iterations = kPaperMaxIterations;   // paper only
  double tolerance_deg = kPaperToleranceDeg;  // paper only: stop when both increments are below
  double max_angle_deg = kMaxAngleDeg;
  bool fit_in_plane_iron = true;  // also fit the in-plane hard/soft iron ellipse
  EstimatorThresholds thresholds{};
};

}  // namespace cgw::calib
