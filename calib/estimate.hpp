// Entry point of the misalignment calibration: estimate (alpha, beta) of a compass mounting from
// a swing (the carrier rotated about its own z axis in one plane), with uncertainty, diagnostics
// and a verdict. Pure: no I/O, no clocks. Frames and model: docs/conventions.md.
#pragma once

#include <span>

#include "calib/calibration_result.hpp"
#include "calib/calibration_sample.hpp"
#include "calib/estimator_options.hpp"

namespace cgw::calib {

// Samples must be in time order (the not_planar test compares the out-of-plane residual with
// the sample-to-sample noise). Never throws on bad data: degenerate input yields a `rejected`
// result with reasons.
CalibrationResult estimate(std::span<const CalibrationSample> samples,
                           const EstimatorOptions& opts = {});

}  // namespace cgw::calib
