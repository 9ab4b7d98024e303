#include "calib/estimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "calib/accel_check.hpp"
#include "calib/deviation.hpp"
#include "calib/in_plane_iron.hpp"
#include "calib/noise_estimate.hpp"
#include "calib/paper_method.hpp"
#include "calib/swing_geometry.hpp"
#include "calib/units.hpp"
#include "calib/verdict.hpp"

namespace cgw::calib {

namespace {

double rms_about_plane(std::span<const Eigen::Vector3d> pts, const Eigen::Vector3d& n,
                       const Eigen::Vector3d& centroid) noexcept {
  double s = 0.0;
  for (const auto& p : pts) {
    const double d = n.dot(p - centroid);
    s += d * d;
  }
  return pts.empty() ? 0.0 : std::sqrt(s / static_cast<double>(pts.size()));
}

}  // namespace

CalibrationResult estimate(std::span<const CalibrationSample> samples,
                           const EstimatorOptions& opts) {
  CalibrationResult r;
  r.method = opts.method;

  std::vector<Eigen::Vector3d> points;
  std::vector<std::size_t> used;  // index into samples of each point
  points.reserve(samples.size());
  used.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].field_sensor.allFinite()) {
      points.push_back(samples[i].field_sensor);
      used.push_back(i);
    }
  }
  Diagnostics diag;
  diag.samples = points.size();
  diag.non_finite_samples = samples.size() - points.size();
  r.samples = points.size();

  const auto geometry = analyse_swing(points, opts.thresholds.max_contiguous_gap_deg);
  if (!geometry) {
    const Verdict v = judge(diag, opts);
    r.quality = Quality::rejected;
    r.reasons = v.reasons;
    r.sigma_alpha_rad = r.sigma_beta_rad = std::numeric_limits<double>::infinity();
    return r;
  }
  const PlaneFit& plane = geometry->plane;

  // The misalignment, by the chosen method.
  bool converged = true;
  if (opts.method == Method::paper) {
    const PaperFit pf = fit_paper(points, opts.max_iterations, deg_to_rad(opts.tolerance_deg));
    r.misalignment = pf.misalignment;
    r.sigma_alpha_rad = pf.sigma_alpha_rad;
    r.sigma_beta_rad = pf.sigma_beta_rad;
    r.iterations = pf.steps;
    converged = pf.converged;
    r.normal = body_z_in_sensor(pf.misalignment);
  } else {
    r.misalignment = plane.misalignment;
    r.sigma_alpha_rad = plane.sigma_alpha_rad;
    r.sigma_beta_rad = plane.sigma_beta_rad;
    r.iterations = {IterationStep{plane.misalignment.alpha_rad, plane.misalignment.beta_rad}};
    r.normal = plane.normal;
  }
  r.residual_rms = rms_about_plane(points, r.normal, plane.centroid);
  r.plane_offset = r.normal.dot(plane.centroid);
  r.coverage_deg = geometry->coverage.coverage_deg;
  r.largest_gap_deg = geometry->coverage.largest_gap_deg;
  r.radius = geometry->circle ? geometry->circle->radius : 0.0;
  r.circle_centre_sensor = geometry->circle_centre_sensor;

  // In-plane iron on the tilt-free body x, y components.
  if (opts.fit_in_plane_iron && r.coverage_deg >= opts.thresholds.min_iron_coverage_deg) {
    const Eigen::Matrix3d body_from_sensor = sensor_from_body(r.misalignment).transpose();
    std::vector<Eigen::Vector2d> xy;
    std::vector<std::optional<double>> refs;
    xy.reserve(points.size());
    refs.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      xy.emplace_back((body_from_sensor * points[i]).head<2>());
      refs.push_back(samples[used[i]].ref_heading_magnetic_deg);
    }
    r.in_plane_iron = fit_in_plane_iron(xy);
    if (r.in_plane_iron) {
      r.deviation = deviation_coefficients(*r.in_plane_iron, xy, refs);
    }
  }

  // Tilt data of samples with a non-finite field are still valid gravity observations.
  r.accel_check = accel_cross_check(samples, r.misalignment);

  diag.coverage_deg = r.coverage_deg;
  diag.radius = r.radius;
  diag.field_magnitude = std::hypot(r.radius, r.plane_offset);
  diag.out_of_plane_rms = plane.residual_rms;
  std::vector<double> out_of_plane;
  out_of_plane.reserve(points.size());
  for (const auto& p : points)
    out_of_plane.push_back(plane.normal.dot(p - plane.centroid));
  diag.noise_sigma = std::max(sequential_noise_sigma(out_of_plane), quantisation_sigma(points));
  r.noise_sigma = diag.noise_sigma;
  diag.misalignment = r.misalignment;
  diag.converged = converged;
  if (r.accel_check) diag.accel_angle_deg = rad_to_deg(r.accel_check->angle_between_rad);
  Verdict v = judge(diag, opts);
  r.quality = v.quality;
  r.reasons = std::move(v.reasons);
  return r;
}

}  // namespace cgw::calib
