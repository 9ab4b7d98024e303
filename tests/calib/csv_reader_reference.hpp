// The CSV reader of compass-calibrate as it was before issue 12 made it fast (git 77151d1,
// tools/compass-calibrate/csv_reader.cpp: getline, a vector per row, an error string per field),
// kept verbatim as the reference of csv_reader_equivalence_test.cpp: the fast reader must give
// the same samples and the same errors, byte for byte, on any input. Test code only.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

#include "tools/compass-calibrate/csv_reader.hpp"

namespace cgw::calib::cli::reference {

namespace detail {
enum Col : std::size_t { kMx, kMy, kMz, kT, kPitch, kRoll, kAx, kAy, kAz, kRef, kKnown };
constexpr std::array<std::string_view, kKnown> kNames = {"mx",   "my", "mz", "t",  "pitch",
                                                         "roll", "ax", "ay", "az", "ref_heading"};
constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

inline std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
    s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
    s.remove_suffix(1);
  return s;
}

inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      out.push_back(trim(line.substr(start, i - start)));
      start = i + 1;
    }
  }
  return out;
}

inline std::string where(std::size_t line, std::size_t column) {
  std::string s = "line " + std::to_string(line);
  if (column > 0) s += ", column " + std::to_string(column);
  return s + ": ";
}

enum class NumberStatus { ok, empty, not_a_number, non_finite, out_of_range };

inline NumberStatus parse_number(std::string_view s, double& out) noexcept {
  if (s.empty()) return NumberStatus::empty;
  if (s.front() == '+') s.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ptr != s.data() + s.size()) return NumberStatus::not_a_number;
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;  // 1e400, 1e-400
  if (ec != std::errc()) return NumberStatus::not_a_number;
  return std::isfinite(out) ? NumberStatus::ok : NumberStatus::non_finite;
}

struct Header {
  std::array<std::size_t, kKnown> index{};
  std::vector<std::string> names;
};

inline bool parse_header(std::string_view line, std::size_t line_no, Header& h, CsvError& err) {
  h.index.fill(kAbsent);
  const auto fields = split(line);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string name = lower(fields[i]);
    h.names.push_back(name);
    const auto it = std::find(kNames.begin(), kNames.end(), name);
    if (it == kNames.end()) continue;
    const auto col = static_cast<std::size_t>(it - kNames.begin());
    if (h.index[col] != kAbsent) {
      err = {line_no, i + 1, where(line_no, i + 1) + "duplicate column '" + name + "'"};
      return false;
    }
    h.index[col] = i;
  }
  for (std::size_t col : {kMx, kMy, kMz}) {
    if (h.index[col] == kAbsent) {
      err = {line_no, 0,
             where(line_no, 0) + "header lacks the required column '" + std::string(kNames[col]) +
                 "' (need mx, my, mz)"};
      return false;
    }
  }
  return true;
}

// One data row; false with err filled when malformed.
inline bool parse_row(std::string_view line, std::size_t line_no, const Header& h,
                      CalibrationSample& s, CsvError& err) {
  const auto fields = split(line);
  if (fields.size() != h.names.size()) {
    const std::size_t col = std::min(fields.size(), h.names.size()) + 1;
    err = {line_no, col,
           where(line_no, col) + "expected " + std::to_string(h.names.size()) +
               " fields (as in the header), found " + std::to_string(fields.size())};
    return false;
  }
  std::array<std::optional<double>, kKnown> v{};
  for (std::size_t col = 0; col < kKnown; ++col) {
    const std::size_t i = h.index[col];
    if (i == kAbsent) continue;
    double x = 0.0;
    const NumberStatus st = parse_number(fields[i], x);
    const bool required = col == kMx || col == kMy || col == kMz;
    // Built only for an error: built for every field, it was most of this oracle's time under
    // ASan (three allocations per field, each with its stack trace recorded).
    const auto prefix = [&] {
      return where(line_no, i + 1) + "'" + std::string(kNames[col]) + "' value '" +
             std::string(fields[i]);
    };
    switch (st) {
      case NumberStatus::ok:
        v[col] = x;
        break;
      case NumberStatus::empty:
        if (required) {
          err = {line_no, i + 1,
                 where(line_no, i + 1) + "'" + std::string(kNames[col]) + "' is empty (required)"};
          return false;
        }
        break;
      case NumberStatus::not_a_number:
        err = {line_no, i + 1, prefix() + "' is not a number"};
        return false;
      case NumberStatus::non_finite:
        err = {line_no, i + 1, prefix() + "' is not finite"};
        return false;
      case NumberStatus::out_of_range:
        err = {line_no, i + 1, prefix() + "' is out of the range of a double"};
        return false;
    }
  }
  s = CalibrationSample{};
  s.field_sensor = Eigen::Vector3d(*v[kMx], *v[kMy], *v[kMz]);
  s.time_s = v[kT];
  if (v[kPitch] && v[kRoll]) {
    s.pitch_sensor_deg = v[kPitch];
    s.roll_sensor_deg = v[kRoll];
  }
  if (v[kAx] && v[kAy] && v[kAz]) s.accel_sensor = Eigen::Vector3d(*v[kAx], *v[kAy], *v[kAz]);
  s.ref_heading_magnetic_deg = v[kRef];
  return true;
}

}  // namespace detail

// rows_hint: room to reserve for the samples (a reallocation copies all of them, and under ASan
// each large one is fresh pages to fault in and poison).
inline CsvResult read_calibration_csv(std::istream& in, bool skip_invalid,
                                      std::size_t rows_hint = 0) {
  using namespace detail;
  CsvResult r;
  r.data.samples.reserve(rows_hint);
  Header header;
  bool have_header = false;
  std::string raw;
  std::size_t line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    std::string_view line = raw;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    if (!have_header) {
      if (!parse_header(t, line_no, header, r.error)) return r;
      have_header = true;
      continue;
    }
    CalibrationSample s;
    CsvError err;
    if (parse_row(t, line_no, header, s, err)) {
      r.data.samples.push_back(s);
    } else if (skip_invalid) {
      ++r.data.skipped_rows;
      r.data.skipped.push_back(std::move(err));
    } else {
      r.error = std::move(err);
      return r;
    }
  }
  if (!have_header) {
    r.error = {0, 0, "no header row (expected a line naming the columns, e.g. 'mx,my,mz')"};
    return r;
  }
  r.ok = true;
  return r;
}

inline CsvResult read_calibration_csv(std::string_view text, bool skip_invalid) {
  std::istringstream in{std::string(text)};
  return read_calibration_csv(in, skip_invalid,
                              static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')));
}

}  // namespace cgw::calib::cli::reference
