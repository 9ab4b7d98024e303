#include "tools/compass-calibrate/csv_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>

namespace cgw::calib::cli {

namespace {

// Speed (issue 12: compass-calibrate on 100k rows in 120 ms, the reader was 190 ms of it): a row
// of plain decimals is read in one pass (parse_row_fast); any other row goes through parse_row,
// which splits it in place into string_views in a fixed array, parses with std::from_chars and
// builds error text only for a field that fails. The input is read in large blocks, never a line
// at a time, and the sample vector is reserved from the input's size. The rules and every
// message are the earlier reader's (tests/calib/csv_reader_equivalence_test.cpp compares the two
// on random input).

enum Col : std::size_t { kMx, kMy, kMz, kT, kPitch, kRoll, kAx, kAy, kAz, kRef, kKnown };
constexpr std::array<std::string_view, kKnown> kNames = {"mx",   "my", "mz", "t",  "pitch",
                                                         "roll", "ax", "ay", "az", "ref_heading"};
constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

// Exactly the characters std::isspace accepts in the "C" locale (compass-calibrate never sets
// another), without a locale table lookup for every character of the file.
constexpr bool is_space(char c) noexcept {
  return c == ' ' || (c >= '\t' && c <= '\r');
}

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_space(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_space(s.back()))
    s.remove_suffix(1);
  return s;
}

// ASCII lower case, as std::tolower in the "C" locale.
std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::string where(std::size_t line, std::size_t column) {
  std::string s = "line " + std::to_string(line);
  if (column > 0) s += ", column " + std::to_string(column);
  return s + ": ";
}

enum class NumberStatus { ok, empty, not_a_number, non_finite, out_of_range };

// Exact powers of ten: every one up to 1e22 is a double.
constexpr std::array<double, 23> kPow10 = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                           1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                           1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The common case of a log, "-12.3456": optional '-', digits, optionally '.' and digits, with a
// digit on both sides of a '.'. When the digits as an integer w fit in 53 bits and there are at
// most 22 after the point, w / 10^k is one correctly rounded division of two exact doubles, the
// very value std::from_chars returns (Clinger's fast path), in about 6 ns where from_chars takes
// 13 (compass_calibrate_bench: 5.5 ms of the reader's 21 ms at 100k rows). Reads from p as far
// as the number goes and returns where it stopped, or nullptr for anything else (exponents, inf,
// nan, long mantissas, junk), which from_chars then decides, errors included.
const char* plain_decimal(const char* p, const char* const end, double& out) noexcept {
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  std::uint64_t w = 0;
  int digits = 0;
  int fraction = 0;
  const char* const int_start = p;
  for (; p != end && *p >= '0' && *p <= '9'; ++p, ++digits)
    w = w * 10 + static_cast<std::uint64_t>(*p - '0');
  if (p == int_start) return nullptr;
  if (p != end && *p == '.') {
    const char* const frac_start = ++p;
    for (; p != end && *p >= '0' && *p <= '9'; ++p, ++digits)
      w = w * 10 + static_cast<std::uint64_t>(*p - '0');
    fraction = static_cast<int>(p - frac_start);
    if (fraction == 0) return nullptr;
  }
  // 19 digits cannot overflow 64 bits; the 53-bit bound keeps w exact as a double.
  if (digits > 19 || fraction > 22 || w > (std::uint64_t{1} << 53)) return nullptr;
  const double v = static_cast<double>(w) / kPow10[static_cast<std::size_t>(fraction)];
  out = negative ? -v : v;
  return p;
}

NumberStatus parse_number(std::string_view s, double& out) noexcept {
  if (s.empty()) return NumberStatus::empty;
  if (s.front() == '+') s.remove_prefix(1);
  if (plain_decimal(s.data(), s.data() + s.size(), out) == s.data() + s.size()) {
    return NumberStatus::ok;
  }
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ptr != s.data() + s.size()) return NumberStatus::not_a_number;
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;  // 1e400, 1e-400
  if (ec != std::errc()) return NumberStatus::not_a_number;
  return std::isfinite(out) ? NumberStatus::ok : NumberStatus::non_finite;
}

constexpr bool required(std::size_t col) noexcept {
  return col == kMx || col == kMy || col == kMz;
}

struct Header {
  std::array<std::size_t, kKnown> index{};  // field index of each known column, or kAbsent
  std::vector<std::size_t> column_of;       // per field: its known column, or kKnown (ignored)
};

bool parse_header(std::string_view line, std::size_t line_no, Header& h, CsvError& err) {
  h.index.fill(kAbsent);
  std::size_t i = 0;
  for (std::size_t start = 0;; ++i) {
    const std::size_t comma = std::min(line.find(',', start), line.size());
    const std::string name = lower(trim(line.substr(start, comma - start)));
    const auto it = std::find(kNames.begin(), kNames.end(), name);
    const auto col = static_cast<std::size_t>(it - kNames.begin());  // kKnown when not found
    h.column_of.push_back(col);
    if (col != kKnown) {
      if (h.index[col] != kAbsent) {
        err = {line_no, i + 1, where(line_no, i + 1) + "duplicate column '" + name + "'"};
        return false;
      }
      h.index[col] = i;
    }
    if (comma == line.size()) break;
    start = comma + 1;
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

// The text of a field that failed, as the message names it.
CsvError field_error(std::size_t line_no, std::size_t field, std::size_t col, std::string_view text,
                     NumberStatus st) {
  const std::size_t c = field + 1;
  if (st == NumberStatus::empty) {
    return {line_no, c,
            where(line_no, c) + "'" + std::string(kNames[col]) + "' is empty (required)"};
  }
  std::string m = where(line_no, c) + "'" + std::string(kNames[col]) + "' value '" +
                  std::string(text) + "' is ";
  switch (st) {
    case NumberStatus::non_finite:
      m += "not finite";
      break;
    case NumberStatus::out_of_range:
      m += "out of the range of a double";
      break;
    default:
      m += "not a number";
      break;
  }
  return {line_no, c, std::move(m)};
}

void fill_sample(const std::array<double, kKnown>& v, const std::array<bool, kKnown>& have,
                 CalibrationSample& s) noexcept {
  s.field_sensor = Eigen::Vector3d(v[kMx], v[kMy], v[kMz]);
  if (have[kT]) s.time_s = v[kT];
  if (have[kPitch] && have[kRoll]) {
    s.pitch_sensor_deg = v[kPitch];
    s.roll_sensor_deg = v[kRoll];
  }
  if (have[kAx] && have[kAy] && have[kAz]) {
    s.accel_sensor = Eigen::Vector3d(v[kAx], v[kAy], v[kAz]);
  }
  if (have[kRef]) s.ref_heading_magnetic_deg = v[kRef];
}

// One data row (already trimmed, not empty, not a comment) into a default-constructed s; false
// with err filled when malformed. The field count is checked before any value, and values in the
// order of kNames (not of the fields), so the first error reported is the same as it always was.
bool parse_row(std::string_view line, std::size_t line_no, const Header& h, CalibrationSample& s,
               CsvError& err) {
  const std::size_t expected = h.column_of.size();
  std::array<std::string_view, kKnown> text{};
  std::size_t found = 0;
  const char* p = line.data();
  const char* const end = p + line.size();
  for (;;) {
    const char* const start = p;
    while (p != end && *p != ',')
      ++p;
    if (found < expected) {
      const std::size_t col = h.column_of[found];
      if (col != kKnown) text[col] = trim({start, static_cast<std::size_t>(p - start)});
    }
    ++found;
    if (p == end) break;
    ++p;  // past the comma: a trailing comma makes one more, empty, field
  }
  if (found != expected) {
    const std::size_t col = std::min(found, expected) + 1;
    err = {line_no, col,
           where(line_no, col) + "expected " + std::to_string(expected) +
               " fields (as in the header), found " + std::to_string(found)};
    return false;
  }
  std::array<double, kKnown> v{};
  std::array<bool, kKnown> have{};
  for (std::size_t col = 0; col < kKnown; ++col) {
    const std::size_t i = h.index[col];
    if (i == kAbsent) continue;
    const NumberStatus st = parse_number(text[col], v[col]);
    if (st == NumberStatus::ok) {
      have[col] = true;
    } else if (st != NumberStatus::empty || required(col)) {
      err = field_error(line_no, i, col, text[col], st);
      return false;
    }
  }
  fill_sample(v, have, s);
  return true;
}

// The row of a well-formed log in one pass over its bytes: the expected number of fields, each
// known one empty (optional only) or a plain decimal (see plain_decimal) with only whitespace
// around it. False, with s untouched, for anything else, which parse_row then reads by the full
// rules and words the error for; where both accept a row they give the same sample.
bool parse_row_fast(std::string_view line, const Header& h, CalibrationSample& s) noexcept {
  const std::size_t expected = h.column_of.size();
  std::array<double, kKnown> v{};
  std::array<bool, kKnown> have{};
  const char* p = line.data();
  const char* const end = p + line.size();
  for (std::size_t i = 0; i < expected; ++i) {
    if (i > 0) {
      if (p == end) return false;  // fewer fields than the header
      ++p;                         // the comma
    }
    const std::size_t col = h.column_of[i];
    if (col == kKnown) {
      while (p != end && *p != ',')
        ++p;
      continue;
    }
    while (p != end && is_space(*p))
      ++p;
    if (p == end || *p == ',') {
      if (required(col)) return false;
      continue;  // empty optional field: absent
    }
    p = plain_decimal(p, end, v[col]);
    if (p == nullptr) return false;
    have[col] = true;
    while (p != end && is_space(*p))
      ++p;
    if (p != end && *p != ',') return false;
  }
  if (p != end) return false;  // more fields than the header
  fill_sample(v, have, s);
  return true;
}

// The reader's state across lines, so that text in memory and a stream read in blocks share
// every rule. Lines are what std::getline would give: split at '\n', a final line without one.
class Reader {
 public:
  // `total_bytes`: the size of the whole input when known (0 otherwise), to size the samples.
  Reader(bool skip_invalid, std::size_t total_bytes)
      : skip_invalid_(skip_invalid), total_bytes_(total_bytes) {}

  // False when reading must stop: the first error without skip_invalid.
  bool line(std::string_view raw) {
    ++line_no_;
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    const std::string_view t = trim(raw);
    if (t.empty() || t.front() == '#') return true;
    if (!have_header_) {
      if (!parse_header(t, line_no_, header_, r_.error)) return false;
      have_header_ = true;
      return true;
    }
    // Parsed in place: no copy of the sample for every row.
    CsvError err;
    CalibrationSample& s = r_.data.samples.emplace_back();
    if (parse_row_fast(t, header_, s) || parse_row(t, line_no_, header_, s, err)) return true;
    r_.data.samples.pop_back();
    if (!skip_invalid_) {
      r_.error = std::move(err);
      return false;
    }
    ++r_.data.skipped_rows;
    r_.data.skipped.push_back(std::move(err));
    return true;
  }

  // Every complete line of `text`, which starts `offset` bytes into the input; returns where the
  // unfinished last line starts (text.size() when text ends with '\n'), or npos when reading
  // must stop. The first `no_newline` bytes are known to hold no '\n' (a long line carried over
  // from the previous block is not scanned again).
  std::size_t lines(std::string_view text, std::size_t offset = 0, std::size_t no_newline = 0) {
    std::size_t pos = 0;
    for (;;) {
      const std::size_t nl = text.find('\n', pos == 0 ? no_newline : pos);
      if (nl == std::string_view::npos) return pos;
      const bool had_header = have_header_;
      if (!line(text.substr(pos, nl - pos))) return std::string_view::npos;
      pos = nl + 1;
      if (!had_header && have_header_) reserve_rows(text.substr(pos), offset + pos);
    }
  }

  CsvResult finish() && {
    if (!have_header_) {
      r_.error = {0, 0, "no header row (expected a line naming the columns, e.g. 'mx,my,mz')"};
      return std::move(r_);
    }
    r_.ok = true;
    return std::move(r_);
  }

  CsvResult failed() && { return std::move(r_); }

 private:
  // Right after the header, which ends `offset` bytes into the input, with the text that follows
  // it in memory: the rows expected from the input's size and the line length of the next 64 KiB
  // (not a count of every '\n', a second pass over the whole text). An estimate with 1/8 to
  // spare: short, the vector grows once more; long, the unused part is never touched.
  void reserve_rows(std::string_view following, std::size_t offset) {
    if (total_bytes_ <= offset) return;
    const std::string_view sample = following.substr(0, std::size_t{64} << 10);
    const auto newlines = static_cast<std::size_t>(std::count(sample.begin(), sample.end(), '\n'));
    if (newlines == 0) return;
    const std::size_t rows = (total_bytes_ - offset) / (sample.size() / newlines);
    r_.data.samples.reserve(rows + rows / 8 + 16);
  }

  bool skip_invalid_;
  std::size_t total_bytes_;
  bool have_header_ = false;
  std::size_t line_no_ = 0;
  Header header_;
  CsvResult r_;
};

// Bytes left in a seekable stream (a file), 0 when it cannot tell (a pipe).
std::size_t remaining_bytes(std::istream& in) {
  const std::istream::pos_type here = in.tellg();
  if (here == std::istream::pos_type(-1)) {
    in.clear();
    return 0;
  }
  in.seekg(0, std::ios::end);
  const std::istream::pos_type end = in.tellg();
  in.clear();
  in.seekg(here);
  if (!in || end == std::istream::pos_type(-1) || end < here) {
    in.clear();
    return 0;
  }
  return static_cast<std::size_t>(end - here);
}

}  // namespace

CsvResult read_calibration_csv(std::istream& in, bool skip_invalid) {
  // Blocks of up to 1 MiB, a read(2) each for a file, and an early error still stops the reading
  // (a huge or endless stream with a bad line 2 fails at once, as it did line by line). A small
  // file gets a block its size (plus one byte, to see the end in the same read), a pipe 64 KiB.
  const std::size_t size = remaining_bytes(in);
  const std::size_t block =
      size > 0 ? std::clamp<std::size_t>(size + 1, 4096, std::size_t{1} << 20) : 65536;
  Reader reader(skip_invalid, size);
  std::string buf;
  std::size_t offset = 0;  // where buf starts in the input
  std::size_t kept = 0;    // bytes of an unfinished line at the front of buf
  for (;;) {
    buf.resize(kept + block);
    in.read(buf.data() + kept, static_cast<std::streamsize>(block));
    const auto got = static_cast<std::size_t>(in.gcount());
    buf.resize(kept + got);
    if (got == 0) break;
    const std::size_t rest = reader.lines(buf, offset, kept);
    if (rest == std::string_view::npos) return std::move(reader).failed();
    buf.erase(0, rest);
    offset += rest;
    kept = buf.size();
  }
  if (kept > 0 && !reader.line(buf)) return std::move(reader).failed();
  return std::move(reader).finish();
}

CsvResult read_calibration_csv(std::string_view text, bool skip_invalid) {
  Reader reader(skip_invalid, text.size());
  const std::size_t rest = reader.lines(text);
  if (rest == std::string_view::npos) return std::move(reader).failed();
  if (rest < text.size() && !reader.line(text.substr(rest))) return std::move(reader).failed();
  return std::move(reader).finish();
}

}  // namespace cgw::calib::cli
