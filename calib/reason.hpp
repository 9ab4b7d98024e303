// Why a calibration result is `poor` or `rejected`. The snake_case codes returned by to_string()
// are a stable public interface (JSON of compass-calibrate, gateway status): never rename one,
// only add. docs/calibration.md says what each means and what the user should do about it.
#pragma once

#include <optional>
#include <string_view>

namespace cgw::calib {

enum class Reason {
  too_few_samples,                // fewer samples than EstimatorThresholds::min_samples
  insufficient_coverage,          // the swing covered less than the good/minimum angle
  field_nearly_parallel_to_axis,  // in-plane radius R small vs the total field: plane undetermined
  not_planar,                     // out-of-plane residual far above the noise: not one plane
  angles_out_of_range,            // |alpha| or |beta| above EstimatorOptions::max_angle_deg
  not_converged,                  // paper method: increments still above tolerance at max count
  accel_disagrees,                // accelerometer and magnetic estimates differ beyond threshold
  non_finite_input,               // a sample had NaN/inf components (it was ignored)
};

// Stable snake_case code, e.g. "field_nearly_parallel_to_axis".
std::string_view to_string(Reason r) noexcept;
std::optional<Reason> reason_from_string(std::string_view code) noexcept;

}  // namespace cgw::calib
