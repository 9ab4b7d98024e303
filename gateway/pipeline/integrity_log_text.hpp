// What the gateway's log says when the integrity stage (gateway/pipeline/integrity_monitor.hpp)
// changes its verdict: one line per change, in words and degrees/microtesla, e.g.
//   "integrity: mount shift suspected: alpha 2.61 +- 0.14 deg, beta 0.68 +- 0.12 deg (committed
//    1.00, -0.50) after 4320 deg of turning; run a calibration to adopt the new mounting"
// Pure: the changes and the report in, the lines and their severity out.
#pragma once

#include <string>
#include <vector>

#include "gateway/pipeline/integrity_monitor.hpp"

namespace cgw::gateway {

enum class LogSeverity : std::uint8_t { info, warning };

struct LogLine {
  LogSeverity severity = LogSeverity::info;
  std::string text;
};

std::vector<LogLine> integrity_log_lines(const IntegrityChanges& changes,
                                         const IntegrityReport& report,
                                         const calib::CalibrationReference& reference);

}  // namespace cgw::gateway
