#include "tools/compass-calibrate/candump_reader.hpp"

#include <cstdlib>
#include <string>

#include "can/candump_format.hpp"
#include "can/messages.hpp"
#include "tools/compass-ctl/gateway_view.hpp"

namespace cgw::calib::cli {

CandumpSwing read_candump_swing(std::istream& in, const can::IdScheme& ids) {
  const auto native = ctl::make_native_profile(ids);
  return read_candump_swing(in, *native);
}

CandumpSwing read_candump_swing(std::istream& in, ctl::CtlProfile& profile) {
  CandumpSwing out;
  ctl::GatewayView view;
  std::string line;
  while (std::getline(in, line)) {
    ++out.lines;
    const auto p = can::parse_candump_line(line);
    if (p.kind == can::CandumpLineKind::blank) continue;
    if (p.kind != can::CandumpLineKind::frame || p.record.fd) {
      ++out.unparsable;
      continue;
    }
    if (profile.fold(p.record.frame, view, 0.0) != can::MessageKind::compass_field_raw) {
      ++out.other_frames;
      continue;
    }
    const auto& m = view.field_raw;
    if (!m || !m->x_sensor_uT || !m->y_sensor_uT || !m->z_sensor_uT) {
      ++out.data.skipped_rows;
      continue;
    }
    CalibrationSample s;
    s.field_sensor = {*m->x_sensor_uT, *m->y_sensor_uT, *m->z_sensor_uT};
    if (!p.record.timestamp.empty()) {
      const std::string ts(p.record.timestamp);
      char* end = nullptr;
      const double t = std::strtod(ts.c_str(), &end);
      if (end && *end == '\0') s.time_s = t;
    }
    out.data.samples.push_back(s);
  }
  // The plot's time axis from the first sample, not from 1970.
  if (!out.data.samples.empty() && out.data.samples.front().time_s) {
    const double t0 = *out.data.samples.front().time_s;
    for (auto& s : out.data.samples) {
      if (s.time_s) *s.time_s -= t0;
    }
  }
  return out;
}

bool looks_like_candump_log(std::string_view first_text) {
  const auto p = can::parse_candump_line(first_text);
  return !first_text.empty() && first_text.front() == '(' && p.kind == can::CandumpLineKind::frame;
}

}  // namespace cgw::calib::cli
