// Fuzzes compass-calibrate's CSV reader (csv_reader.hpp), strict and skip_invalid, from text and a
// stream: bit-for-bit the samples and errors of the reader it replaced (tests/calib/
// csv_reader_reference.hpp), finite numbers only, errors naming their line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>

#include "tests/calib/csv_reader_reference.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/compass-calibrate/csv_reader.hpp"

namespace {

using namespace cgw::calib::cli;
using cgw::fuzz::finite_or_absent;

bool starts_with_line(const CsvError& e) {
  return e.line == 0 || std::string_view(e.message).starts_with("line ");
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || same_bits(*a, *b));
}
bool same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
bool same(const CsvError& a, const CsvError& b) {
  return a.line == b.line && a.column == b.column && a.message == b.message;
}

// Everything a caller can see, as tests/calib/csv_reader_equivalence_test.cpp compares it.
bool same(const CsvResult& got, const CsvResult& want) {
  if (got.ok != want.ok || !same(got.error, want.error)) return false;
  const CsvData& g = got.data;
  const CsvData& w = want.data;
  if (g.samples.size() != w.samples.size() || g.skipped_rows != w.skipped_rows ||
      g.skipped.size() != w.skipped.size()) {
    return false;
  }
  for (std::size_t i = 0; i < g.samples.size(); ++i) {
    const cgw::calib::CalibrationSample& a = g.samples[i];
    const cgw::calib::CalibrationSample& b = w.samples[i];
    if (!same(a.field_sensor, b.field_sensor) || !same(a.pitch_sensor_deg, b.pitch_sensor_deg) ||
        !same(a.roll_sensor_deg, b.roll_sensor_deg) || !same(a.time_s, b.time_s) ||
        !same(a.ref_heading_magnetic_deg, b.ref_heading_magnetic_deg) ||
        a.accel_sensor.has_value() != b.accel_sensor.has_value() ||
        (a.accel_sensor && !same(*a.accel_sensor, *b.accel_sensor))) {
      return false;
    }
  }
  for (std::size_t i = 0; i < g.skipped.size(); ++i) {
    if (!same(g.skipped[i], w.skipped[i])) return false;
  }
  return true;
}

void check(const CsvResult& r, bool skip_invalid) {
  if (!r.ok) {
    CGW_FUZZ_CHECK(!r.error.message.empty() && starts_with_line(r.error));
    return;
  }
  for (const cgw::calib::CalibrationSample& s : r.data.samples) {
    CGW_FUZZ_CHECK(s.field_sensor.allFinite());
    CGW_FUZZ_CHECK(finite_or_absent(s.pitch_sensor_deg) && finite_or_absent(s.roll_sensor_deg));
    CGW_FUZZ_CHECK(s.pitch_sensor_deg.has_value() == s.roll_sensor_deg.has_value());
    CGW_FUZZ_CHECK(!s.accel_sensor || s.accel_sensor->allFinite());
    CGW_FUZZ_CHECK(finite_or_absent(s.ref_heading_magnetic_deg) && finite_or_absent(s.time_s));
  }
  CGW_FUZZ_CHECK(r.data.skipped_rows == r.data.skipped.size());
  if (!skip_invalid) CGW_FUZZ_CHECK(r.data.skipped_rows == 0);
  for (const CsvError& e : r.data.skipped)
    CGW_FUZZ_CHECK(e.line > 0 && starts_with_line(e));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = cgw::fuzz::as_text(data, size);
  const CsvResult strict = read_calibration_csv(text, false);
  const CsvResult lenient = read_calibration_csv(text, true);
  check(strict, false);
  check(lenient, true);
  const CsvResult want_strict = reference::read_calibration_csv(text, false);
  const CsvResult want_lenient = reference::read_calibration_csv(text, true);
  CGW_FUZZ_CHECK(same(strict, want_strict));
  CGW_FUZZ_CHECK(same(lenient, want_lenient));
  // The stream reader (compass-calibrate's files and stdin) in one mode per input: each call
  // takes a 1 MiB block, which costs more under ASan than the rest of the run.
  const bool skip = (size & 1) != 0;
  std::istringstream stream{std::string(text)};
  CGW_FUZZ_CHECK(same(read_calibration_csv(stream, skip), skip ? want_lenient : want_strict));
  if (strict.ok) {
    CGW_FUZZ_CHECK(lenient.ok && lenient.data.skipped_rows == 0);
    CGW_FUZZ_CHECK(lenient.data.samples.size() == strict.data.samples.size());
  }
  return 0;
}
