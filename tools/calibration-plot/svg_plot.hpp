// The calibration figure shared by compass-calibrate (--plot) and compass-ctl (--report), in the
// spirit of the seed paper's Figs. 3-5: X-Z and Y-Z scatter before and after compensation, the
// three components against time (or sample index) before and after, Z before and after on its
// own scale (where the misalignment shows), a table of the result; then the components against
// the carrier heading before (sensor frame) and after (body frame), the body x-y trace with the
// fitted in-plane iron ellipse, and the heading deviation curve A..E with the out-of-plane
// residual (as an angle, residual / R). Plain SVG 1.1 text, no scripts or
// external fonts. Large inputs are thinned to at most kMaxPlotPoints points per series (the fit
// always uses every sample).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "calib/calibration_result.hpp"
#include "calib/calibration_sample.hpp"

namespace cgw::calib::cli {

inline constexpr std::size_t kMaxPlotPoints = 2000;

struct PlotLabels {
  std::string title;
  std::string field_unit = "input units";  // shown on the field axes, e.g. "uT"
  // Rows appended to the result table (e.g. the gateway's own answer beside this estimate).
  std::vector<std::pair<std::string, std::string>> extra_rows;
};

// `s` with & < > " as XML entities, for text inside SVG or HTML.
std::string xml_escape(const std::string& s);

// The time axis is t (s) when every sample has one, else the sample index.
std::string render_calibration_svg(std::span<const CalibrationSample> samples,
                                   const CalibrationResult& result, const PlotLabels& labels);

}  // namespace cgw::calib::cli
