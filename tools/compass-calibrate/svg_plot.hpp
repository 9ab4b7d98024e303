// The --plot figure of compass-calibrate, in the spirit of the seed paper's Figs. 3-5: X-Z and
// Y-Z scatter before and after compensation, the three components against sample index before
// and after, Z before and after on its own scale (where the misalignment shows), and a table of
// the result. Plain SVG 1.1 text, no scripts or external fonts. Large inputs are thinned to at
// most kMaxPlotPoints points per series (the fit always uses every sample).
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "calib/calibration_result.hpp"
#include "calib/calibration_sample.hpp"

namespace cgw::calib::cli {

inline constexpr std::size_t kMaxPlotPoints = 2000;

struct PlotLabels {
  std::string title;
  std::string field_unit = "input units";  // shown on the field axes, e.g. "uT"
};

// The time axis is t (s) when every sample has one, else the sample index.
std::string render_calibration_svg(std::span<const CalibrationSample> samples,
                                   const CalibrationResult& result, const PlotLabels& labels);

}  // namespace cgw::calib::cli
