// compass-calibrate's fast CSV reader against the reader it replaced (csv_reader_reference.hpp):
// on random, partly malformed inputs, through text in memory, a seekable stream and a pipe-like
// stream, strict and with skip_invalid, both must give the same samples (bit for bit) and the
// same errors (line, column and message, byte for byte).
#include <bit>
#include <cstdint>
#include <cstring>
#include <random>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/calib/csv_reader_reference.hpp"
#include "tools/compass-calibrate/csv_reader.hpp"

namespace cgw::calib::cli {
namespace {

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

::testing::AssertionResult same_optional(const char* what, const std::optional<double>& a,
                                         const std::optional<double>& b) {
  if (a.has_value() != b.has_value() || (a && bits(*a) != bits(*b))) {
    return ::testing::AssertionFailure() << what << ": " << (a ? std::to_string(*a) : "absent")
                                         << " vs " << (b ? std::to_string(*b) : "absent");
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult same_vector(const char* what, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b) {
  for (int i = 0; i < 3; ++i) {
    if (bits(a[i]) != bits(b[i])) {
      return ::testing::AssertionFailure() << what << "[" << i << "]: " << a[i] << " vs " << b[i];
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult same_error(const CsvError& a, const CsvError& b) {
  if (a.line != b.line || a.column != b.column || a.message != b.message) {
    return ::testing::AssertionFailure()
           << "error '" << a.message << "' (" << a.line << ", " << a.column << ") vs '" << b.message
           << "' (" << b.line << ", " << b.column << ")";
  }
  return ::testing::AssertionSuccess();
}

// Everything a caller can see: ok, the error, every sample and every skipped row.
::testing::AssertionResult same(const CsvResult& got, const CsvResult& want) {
  if (got.ok != want.ok) {
    return ::testing::AssertionFailure()
           << "ok " << got.ok << " vs " << want.ok << " ('" << got.error.message << "' vs '"
           << want.error.message << "')";
  }
  if (auto e = same_error(got.error, want.error); !e) return e;
  const auto& g = got.data;
  const auto& w = want.data;
  if (g.samples.size() != w.samples.size()) {
    return ::testing::AssertionFailure() << g.samples.size() << " samples vs " << w.samples.size();
  }
  for (std::size_t i = 0; i < g.samples.size(); ++i) {
    const CalibrationSample& a = g.samples[i];
    const CalibrationSample& b = w.samples[i];
    ::testing::AssertionResult r = same_vector("field", a.field_sensor, b.field_sensor);
    if (r) r = same_optional("pitch", a.pitch_sensor_deg, b.pitch_sensor_deg);
    if (r) r = same_optional("roll", a.roll_sensor_deg, b.roll_sensor_deg);
    if (r) r = same_optional("ref_heading", a.ref_heading_magnetic_deg, b.ref_heading_magnetic_deg);
    if (r) r = same_optional("t", a.time_s, b.time_s);
    if (r && a.accel_sensor.has_value() != b.accel_sensor.has_value()) {
      r = ::testing::AssertionFailure() << "accel presence";
    }
    if (r && a.accel_sensor) r = same_vector("accel", *a.accel_sensor, *b.accel_sensor);
    if (!r) return r << " in sample " << i;
  }
  if (g.skipped_rows != w.skipped_rows || g.skipped.size() != w.skipped.size()) {
    return ::testing::AssertionFailure() << g.skipped_rows << " skipped vs " << w.skipped_rows;
  }
  for (std::size_t i = 0; i < g.skipped.size(); ++i) {
    if (auto e = same_error(g.skipped[i], w.skipped[i]); !e) return e << " in skipped row " << i;
  }
  return ::testing::AssertionSuccess();
}

// A stream that cannot seek and hands out its text in pieces of random size, as a pipe does.
class PipeBuf : public std::streambuf {
 public:
  PipeBuf(std::string text, std::uint64_t seed) : text_(std::move(text)), rng_(seed) {}

 protected:
  int_type underflow() override {
    if (pos_ >= text_.size()) return traits_type::eof();
    const std::size_t n = std::min<std::size_t>(text_.size() - pos_, 1 + rng_() % 5000);
    char* b = text_.data() + pos_;
    setg(b, b, b + n);
    pos_ += n;
    return traits_type::to_int_type(*b);
  }

 private:
  std::string text_;
  std::mt19937_64 rng_;
  std::size_t pos_ = 0;
};

// The new reader through all three ways in, each against the reference.
void expect_same_as_reference(const std::string& text, bool skip_invalid, std::uint64_t seed) {
  const CsvResult want = reference::read_calibration_csv(std::string_view(text), skip_invalid);
  EXPECT_TRUE(same(read_calibration_csv(std::string_view(text), skip_invalid), want))
      << "from memory, skip_invalid " << skip_invalid << ", text:\n"
      << text;
  std::istringstream seekable(text);
  EXPECT_TRUE(same(read_calibration_csv(seekable, skip_invalid), want))
      << "from a seekable stream, skip_invalid " << skip_invalid << ", text:\n"
      << text;
  PipeBuf pipe_buf(text, seed);
  std::istream pipe(&pipe_buf);
  EXPECT_TRUE(same(read_calibration_csv(pipe, skip_invalid), want))
      << "from a pipe, skip_invalid " << skip_invalid << ", text:\n"
      << text;
}

class Gen {
 public:
  explicit Gen(std::uint64_t seed) : rng_(seed) {}

  std::size_t below(std::size_t n) { return static_cast<std::size_t>(rng_() % n); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }

  std::string digits(std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i)
      s += static_cast<char>('0' + below(10));
    return s;
  }

  // Mostly plain decimals of every length around the fast path's limits (19 digits, 2^53,
  // 22 decimals), plus every other form from_chars meets or refuses.
  std::string number() {
    static const std::vector<std::string> odd = {"nan",
                                                 "-nan",
                                                 "inf",
                                                 "-inf",
                                                 "+inf",
                                                 "Infinity",
                                                 "1e400",
                                                 "-1e400",
                                                 "1e-400",
                                                 "0x10",
                                                 ".5",
                                                 "5.",
                                                 "-.5",
                                                 "-5.",
                                                 "+5",
                                                 "++5",
                                                 "+-5",
                                                 "-+5",
                                                 "--5",
                                                 "1e5",
                                                 "1E-5",
                                                 "2.5e+3",
                                                 "e5",
                                                 "1e",
                                                 "1.2.3",
                                                 "-",
                                                 "+",
                                                 ".",
                                                 "-0",
                                                 "-0.0",
                                                 "0",
                                                 "00012.5",
                                                 "1,5",
                                                 "4x5.0",
                                                 "1_000",
                                                 " 7 ",
                                                 "\t8\t",
                                                 "9 9",
                                                 "0.0000000000000000000001",
                                                 "9007199254740992",
                                                 "9007199254740993",
                                                 "9007199254740991.5",
                                                 "18446744073709551615",
                                                 "18446744073709551616",
                                                 "1234567890123456789",
                                                 "12345678901234567890",
                                                 "0.1234567890123456789012",
                                                 "0.12345678901234567890123",
                                                 "4.9e-324",
                                                 "2.2250738585072014e-308",
                                                 "1.7976931348623157e308",
                                                 "1.7976931348623159e308"};
    const std::size_t k = below(20);
    if (k == 0) return odd[below(odd.size())];
    if (k == 1) return "";
    std::string s = chance(0.4) ? "-" : (chance(0.05) ? "+" : "");
    const std::size_t int_digits = 1 + below(chance(0.2) ? 20 : 4);
    s += digits(int_digits);
    if (chance(0.85)) {
      s += '.';
      s += digits(1 + below(chance(0.2) ? 24 : 6));
    }
    if (chance(0.03)) {
      s += 'e';
      s += std::to_string(static_cast<int>(below(40)) - 20);
    }
    if (chance(0.05)) {
      s.insert(s.begin(), ' ');
      s += chance(0.5) ? ' ' : '\t';
    }
    return s;
  }

  std::string header(std::size_t& fields) {
    static const std::vector<std::vector<std::string>> headers = {
        {"mx", "my", "mz"},
        {"t", "mx", "my", "mz", "pitch", "roll", "ref_heading", "temp_c"},
        {"ax", "ay", "az", "MX", " My ", "mZ"},
        {"mz", "ref_heading", "t", "my", "mx", "roll", "pitch", "az", "ay", "ax", "extra"},
        {"mx", "my", "mz", "pitch"},
        {"mx", "", "my", "mz", ""},
        {"mx", "my"},
        {"mx", "mx", "mz"},
        {"Ref_Heading", "mx", "my", "mz", "t", "T"},
    };
    const auto& h = headers[chance(0.9) ? below(5) : below(headers.size())];
    fields = h.size();
    std::string s;
    for (std::size_t i = 0; i < h.size(); ++i)
      s += (i ? "," : "") + h[i];
    return s;
  }

  std::string eol() {
    const std::size_t k = below(20);
    return k == 0 ? "\r\n" : (k == 1 ? " \n" : (k == 2 ? "\r\r\n" : "\n"));
  }

  // Appends are used throughout, not chains of +: the order of the random draws is then fixed,
  // and g++ 12 -O3 has no chance to raise its false -Wrestrict (GCC bug 105329).
  void append_blank_or_comment(std::string& s) {
    if (chance(0.5)) {
      s += "# comment, with, commas";
      s += eol();
    } else if (chance(0.5)) {
      s += '\n';
    } else {
      s += "  \t";
      s += eol();
    }
  }

  std::string document() {
    std::string s;
    while (chance(0.3))
      append_blank_or_comment(s);
    std::size_t fields = 0;
    s += header(fields);
    s += eol();
    const std::size_t rows = below(12);
    for (std::size_t r = 0; r < rows; ++r) {
      if (chance(0.05)) {
        s += '#';
        s += number();
        s += ',';
        s += number();
        s += eol();
      }
      if (chance(0.05)) s += eol();
      std::size_t n = fields;
      if (chance(0.05)) n = fields + 1;
      if (chance(0.05) && fields > 0) n = fields - 1;
      for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) s += ',';
        s += chance(0.7) ? plain() : number();
      }
      s += r + 1 == rows && chance(0.3) ? std::string() : eol();
    }
    return mutate(s);
  }

  // A value as a logger writes it: the fast path's case.
  std::string plain() {
    std::string s = chance(0.4) ? "-" : "";
    s += digits(1 + below(3));
    s += '.';
    s += digits(1 + below(5));
    return s;
  }

  // A few random edits with the characters the reader cares about.
  std::string mutate(std::string s) {
    static const std::string alphabet = ",\r\n#\t .-+eE0123456789xnaif\v\f";
    const std::size_t edits = chance(0.5) ? 0 : 1 + below(3);
    for (std::size_t e = 0; e < edits && !s.empty(); ++e) {
      const std::size_t at = below(s.size());
      const char c = alphabet[below(alphabet.size())];
      switch (below(3)) {
        case 0:
          s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), c);
          break;
        case 1:
          s.erase(at, 1);
          break;
        default:
          s[at] = c;
          break;
      }
    }
    return s;
  }

 private:
  std::mt19937_64 rng_;
};

TEST(CsvReaderEquivalence, RandomInputsGiveTheReferenceResult) {
  Gen gen(20260101);
  for (int i = 0; i < 10000; ++i) {
    const std::string text = gen.document();
    for (bool skip : {false, true})
      expect_same_as_reference(text, skip, static_cast<std::uint64_t>(i));
    if (HasFailure()) break;  // one input is enough to look at
  }
}

// Every number through a one-column-of-interest file, so that the fast decimal path is checked
// against from_chars bit for bit (the reference parses every number with from_chars).
TEST(CsvReaderEquivalence, NumbersAreTheValuesOfFromChars) {
  Gen gen(7);
  std::string text = "mx,my,mz\n";
  std::size_t rows = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::string x = gen.number();
    text += x + ",1,2\n";
    ++rows;
  }
  for (bool skip : {false, true}) {
    const CsvResult want = reference::read_calibration_csv(std::string_view(text), skip);
    EXPECT_TRUE(same(read_calibration_csv(std::string_view(text), skip), want));
  }
  // Strict stops at the first bad number; with skip_invalid every row counts.
  const CsvResult all = read_calibration_csv(std::string_view(text), true);
  EXPECT_EQ(all.data.samples.size() + all.data.skipped_rows, rows);
  EXPECT_GT(all.data.samples.size(), rows / 2);
}

// Inputs larger than the stream reader's 1 MiB blocks: lines cut by block ends, errors past the
// first block, a line longer than a block, a header after a block of comments.
TEST(CsvReaderEquivalence, LargeInputsAcrossReadBlocks) {
  Gen gen(99);
  std::string rows;
  for (int i = 0; i < 50000; ++i)
    for (const char* sep : {",", ",", "\n"}) {
      rows += gen.plain();
      rows += sep;
    }
  const std::string header = "mx,my,mz\n";
  for (bool skip : {false, true}) {
    expect_same_as_reference(header + rows, skip, 1);
    expect_same_as_reference(header + rows + rows + "1,2\n" + rows, skip, 2);
    expect_same_as_reference(header + rows + "1,2," + std::string(3u << 20, ' ') + "3\n" + rows,
                             skip, 3);
    expect_same_as_reference(std::string(1500000, '#') + "\n" + header + rows, skip, 4);
    expect_same_as_reference(header + rows + "1,2,3", skip, 5);  // no final newline
  }
}

// A line end at, just before and just after the end of a read block (64 KiB from a pipe, 1 MiB
// from a file of more than that), as "\n" and as "\r\n" split by the block end, then a bad row.
TEST(CsvReaderEquivalence, LineEndsAroundABlockEnd) {
  const std::string row = "1.5,2.5,3.5\n";
  for (const std::size_t block : {std::size_t{65536}, std::size_t{1} << 20}) {
    for (int shift = -2; shift <= 2; ++shift) {
      for (const char* eol : {"\n", "\r\n"}) {
        std::string text = "mx,my,mz\n";
        while (text.size() + 2 * row.size() < block)
          text += row;
        // One row padded with spaces so that its last byte ('\n') is at block - 1 + shift.
        const auto target = static_cast<std::size_t>(static_cast<long>(block) - 1 + shift);
        const std::string body = "4,5,6";
        const std::size_t pad = target + 1 - text.size() - body.size() - std::strlen(eol);
        text += std::string(pad, ' ') + body + eol;
        ASSERT_EQ(text.size(), target + 1);
        text += "7,8,9\n1,2\n";
        while (text.size() < block + 4096)
          text += row;
        for (bool skip : {false, true})
          expect_same_as_reference(text, skip, static_cast<std::uint64_t>(shift + 10));
      }
    }
  }
}

}  // namespace
}  // namespace cgw::calib::cli
