#include "gateway/pipeline/integrity_log_text.hpp"

#include <fmt/format.h>

#include "calib/units.hpp"

namespace cgw::gateway {
namespace {

using calib::rad_to_deg;

std::string estimate_text(const calib::MountEstimate& e) {
  return fmt::format("alpha {:.2f} +- {:.2f} deg, beta {:.2f} +- {:.2f} deg",
                     rad_to_deg(e.misalignment.alpha_rad), rad_to_deg(e.sigma_alpha_rad),
                     rad_to_deg(e.misalignment.beta_rad), rad_to_deg(e.sigma_beta_rad));
}

}  // namespace

std::vector<LogLine> integrity_log_lines(const IntegrityChanges& changes,
                                         const IntegrityReport& report,
                                         const calib::CalibrationReference& reference) {
  std::vector<LogLine> lines;
  const calib::MountMonitorStatus& m = report.mount;
  const std::string committed =
      fmt::format("committed {:.2f}, {:.2f}", rad_to_deg(reference.misalignment.alpha_rad),
                  rad_to_deg(reference.misalignment.beta_rad));
  if (changes.mount_state) {
    switch (m.state) {
      case calib::MountState::shift_suspected:
        lines.push_back(
            {LogSeverity::warning,
             "integrity: mount shift suspected: " +
                 (m.magnetic ? estimate_text(*m.magnetic) : std::string("no estimate")) + " (" +
                 committed + ") " +
                 fmt::format("after {:.0f} deg of turning", m.window_turning_deg) +
                 "; the heading is compensated with the committed mounting until a new "
                 "calibration is committed"});
        break;
      case calib::MountState::consistent:
        lines.push_back(
            {LogSeverity::info,
             "integrity: mount consistent with the committed calibration: " +
                 (m.magnetic ? estimate_text(*m.magnetic) : std::string("no estimate")) + " (" +
                 committed + ")"});
        break;
      case calib::MountState::unknown:
        lines.push_back(
            {LogSeverity::info, "integrity: mount unknown (not enough turning in the window yet)"});
        break;
    }
  }
  if (changes.disagreement) {
    if (m.estimates_disagree && m.magnetic && m.tilt) {
      lines.push_back({LogSeverity::warning,
                       "integrity: the magnetic and the tilt-based mount estimates disagree: "
                       "magnetic " +
                           estimate_text(*m.magnetic) + ", tilt " + estimate_text(*m.tilt) +
                           " (the accelerometer and the magnetometer may not be aligned)"});
    } else {
      lines.push_back(
          {LogSeverity::info, "integrity: the magnetic and the tilt-based estimates agree again"});
    }
  }
  if (changes.disturbance) {
    const calib::FieldDisturbanceStatus& d = report.disturbance;
    if (d.disturbed) {
      lines.push_back(
          {LogSeverity::warning,
           fmt::format(
               "integrity: magnetic disturbance: field magnitude {:+.1f} uT, inclination {:+.1f} "
               "deg from the calibration's; heading 1-sigma {:.1f} deg (disturbance {})",
               d.magnitude_deviation, d.inclination_deviation_deg, d.heading_sigma_deg,
               d.disturbances)});
    } else {
      lines.push_back(
          {LogSeverity::info,
           fmt::format("integrity: magnetic disturbance over; heading 1-sigma {:.1f} deg",
                       d.heading_sigma_deg)});
    }
  }
  return lines;
}

}  // namespace cgw::gateway
