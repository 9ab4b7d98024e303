#include "calib/verdict.hpp"

#include <cmath>

#include "calib/units.hpp"

namespace cgw::calib {

Verdict judge(const Diagnostics& d, const EstimatorOptions& opts) {
  const EstimatorThresholds& t = opts.thresholds;
  Verdict v;
  const auto flag = [&v](Reason r, Quality q) {
    v.reasons.push_back(r);
    v.quality = worst(v.quality, q);
  };

  if (d.samples < t.min_samples) flag(Reason::too_few_samples, Quality::rejected);
  if (d.coverage_deg < t.min_coverage_deg) {
    flag(Reason::insufficient_coverage, Quality::rejected);
  } else if (d.coverage_deg < t.good_coverage_deg) {
    flag(Reason::insufficient_coverage, Quality::poor);
  }
  const double ratio = d.field_magnitude > 0.0 ? d.radius / d.field_magnitude : 0.0;
  if (ratio < t.min_radius_ratio) {
    flag(Reason::field_nearly_parallel_to_axis, Quality::rejected);
  } else if (ratio < t.poor_radius_ratio) {
    flag(Reason::field_nearly_parallel_to_axis, Quality::poor);
  }
  // Out-of-plane scatter far above the sample-to-sample noise: the out-of-plane motion is smooth,
  // i.e. the carrier tilted while turning or the sensor moved. The relative floor keeps
  // noise-free (rounding-level) data from tripping the ratio.
  if (d.out_of_plane_rms > t.not_planar_noise_ratio * d.noise_sigma &&
      d.out_of_plane_rms > t.not_planar_min_relative * d.radius) {
    flag(Reason::not_planar, Quality::rejected);
  }
  const double limit = deg_to_rad(opts.max_angle_deg);
  if (!(std::abs(d.misalignment.alpha_rad) <= limit) ||
      !(std::abs(d.misalignment.beta_rad) <= limit)) {
    flag(Reason::angles_out_of_range, Quality::rejected);
  }
  if (!d.converged) flag(Reason::not_converged, Quality::poor);
  if (d.accel_angle_deg && !(*d.accel_angle_deg <= t.accel_disagree_deg)) {
    flag(Reason::accel_disagrees, Quality::poor);
  }
  if (d.non_finite_samples > 0) flag(Reason::non_finite_input, Quality::poor);
  return v;
}

}  // namespace cgw::calib
