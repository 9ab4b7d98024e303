// Reads a calibration swing from CSV text (compass-calibrate's input format, docs/calibration.md):
// a header row naming the columns; required mx, my, mz (sensor-frame field, any consistent unit);
// optional t (s), pitch, roll (deg, sensor), ax, ay, az (specific force, any unit), ref_heading
// (deg, magnetic). Column order is free, names are case-insensitive, extra columns are ignored,
// lines starting with '#' and blank lines are ignored. An empty optional field means "absent".
// A malformed row (wrong field count, a non-number, NaN/inf) is an error naming the line and
// column, or, with skip_invalid, skipped and counted.
#pragma once

#include <cstddef>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "calib/calibration_sample.hpp"

namespace cgw::calib::cli {

struct CsvError {
  std::size_t line = 0;    // 1-based physical line; 0 when not tied to a line
  std::size_t column = 0;  // 1-based field index; 0 when not tied to a column
  std::string message;     // complete human-readable text, starting "line L, column C: "
};

struct CsvData {
  std::vector<CalibrationSample> samples;
  std::size_t skipped_rows = 0;
  std::vector<CsvError> skipped;  // why each skipped row was skipped (skip_invalid)
};

struct CsvResult {
  CsvData data;
  bool ok = false;
  CsvError error;  // when !ok
};

// The stream is read in blocks of up to 1 MiB, and no further than the first error (without
// skip_invalid); a seekable stream's size is used to reserve the samples.
CsvResult read_calibration_csv(std::istream& in, bool skip_invalid);
CsvResult read_calibration_csv(std::string_view text, bool skip_invalid);

}  // namespace cgw::calib::cli
