// The calibration report of a compass-ctl session: the CompassFieldRaw frames seen while the
// gateway collected (sensor frame, µT) are estimated again with the calib library — the same
// math as the gateway — and drawn with the shared calibration figure
// (tools/calibration-plot/svg_plot.hpp); the gateway's own answer from CalibrationResult is
// added to the summary table. SVG, or one self-contained HTML file with the SVG inline.
// Pure: samples and results in, text out.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calib/calibration_result.hpp"
#include "calib/calibration_sample.hpp"
#include "can/messages.hpp"

namespace cgw::ctl {

class SessionRecorder {
 public:
  // A frame with a not-available component is no sample.
  void add(const can::CompassFieldRawMsg& m, double t_s);
  const std::vector<calib::CalibrationSample>& samples() const { return samples_; }

 private:
  std::vector<calib::CalibrationSample> samples_;
};

enum class ReportFormat { svg, html };
// By the file name's extension (.html/.htm, else SVG).
ReportFormat report_format_for(const std::string& path);

struct SessionReport {
  calib::CalibrationResult local;  // this tool's estimate from the recorded samples
  std::string text;                // the SVG or HTML document
};
SessionReport render_session_report(const std::vector<calib::CalibrationSample>& samples,
                                    const std::optional<can::CalibrationResultMsg>& gateway,
                                    const can::CalibrationStatusMsg& status,
                                    const std::string& title, ReportFormat format);

}  // namespace cgw::ctl
