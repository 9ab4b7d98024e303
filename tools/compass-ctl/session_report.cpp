#include "tools/compass-ctl/session_report.hpp"

#include "calib/estimate.hpp"
#include "can/number_text.hpp"
#include "can/protocol_enum_names.hpp"
#include "tools/calibration-plot/svg_plot.hpp"
#include "tools/compass-ctl/ctl_words.hpp"

namespace cgw::ctl {

namespace {

std::string opt_deg(const std::optional<double>& v, int decimals) {
  return v ? can::fixed_decimal(*v, decimals) + "\u00b0" : "n/a";
}

}  // namespace

void SessionRecorder::add(const can::CompassFieldRawMsg& m, double t_s) {
  if (!m.x_sensor_uT || !m.y_sensor_uT || !m.z_sensor_uT) return;
  calib::CalibrationSample s;
  s.field_sensor = {*m.x_sensor_uT, *m.y_sensor_uT, *m.z_sensor_uT};
  s.time_s = t_s;
  samples_.push_back(s);
}

ReportFormat report_format_for(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  return ext == "html" || ext == "htm" ? ReportFormat::html : ReportFormat::svg;
}

SessionReport render_session_report(const std::vector<calib::CalibrationSample>& samples,
                                    const std::optional<can::CalibrationResultMsg>& gateway,
                                    const can::CalibrationStatusMsg& status,
                                    const std::string& title, ReportFormat format) {
  SessionReport rep;
  rep.local = calib::estimate(samples, calib::EstimatorOptions{});
  calib::cli::PlotLabels labels{title, "uT", {}};
  std::vector<std::pair<std::string, std::string>> gw;
  if (gateway) {
    gw.emplace_back("gateway \u03b1, \u03b2", opt_deg(gateway->alpha_deg, 3) + ", " +
                                                  opt_deg(gateway->beta_deg, 3) + " (\u00b1 " +
                                                  opt_deg(gateway->sigma_alpha_deg, 3) + ", " +
                                                  opt_deg(gateway->sigma_beta_deg, 3) + ")");
    gw.emplace_back("gateway quality",
                    gateway->quality ? std::string(can::wire_name(*gateway->quality)) : "n/a");
  }
  gw.emplace_back("gateway state", std::string(can::wire_name(status.state)) + ", " +
                                       (status.samples ? std::to_string(*status.samples) : "?") +
                                       " samples, coverage " + opt_deg(status.coverage_deg, 1));
  gw.emplace_back("gateway reason", reason_words(status.reason, status.coverage_deg, false));
  gw.emplace_back("frames in this report", std::to_string(samples.size()) + " CompassFieldRaw");
  labels.extra_rows = gw;
  const std::string svg = calib::cli::render_calibration_svg(samples, rep.local, labels);
  if (format == ReportFormat::svg) {
    rep.text = svg;
    return rep;
  }
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
      calib::cli::xml_escape(title) +
      "</title><style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
      "td{padding:2px 12px;border-bottom:1px solid #ddd}</style></head><body>\n<h1>" +
      calib::cli::xml_escape(title) + "</h1>\n<table>\n";
  for (const auto& [k, v] : gw) {
    html += "<tr><td>" + calib::cli::xml_escape(k) + "</td><td>" + calib::cli::xml_escape(v) +
            "</td></tr>\n";
  }
  html += "</table>\n";
  // The SVG inline, without its XML declaration (not allowed inside HTML).
  const auto start = svg.find("<svg");
  html += svg.substr(start == std::string::npos ? 0 : start);
  html += "</body></html>\n";
  rep.text = html;
  return rep;
}

}  // namespace cgw::ctl
