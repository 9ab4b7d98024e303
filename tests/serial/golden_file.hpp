// Loading tests/data/serial/*.golden (serial lines <-> expected samples) and hostile_lines.tsv,
// and checking a ParseResult against a golden expectation.
#pragma once

#include <array>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "gateway/serial/protocol.hpp"

namespace cgw::serial::test {

struct GoldenCase {
  std::string file;
  int line_no = 0;
  std::string line;         // unescaped
  std::string expectation;  // "heading=1 pitch=2" / "reject=..." / "message=..."
  ParserConfig config;
  std::string load_error;  // set on a single case when the file could not be read
};

// Reads <source>/tests/data/serial/<name>.
std::vector<GoldenCase> load_golden(const std::string& name);

struct HostileCase {
  std::string name;
  int line_no = 0;
  std::array<std::string, 4> reasons;  // indexed by Protocol (the file's columns differ)
  std::string line;
  std::string load_error;
};
std::vector<HostileCase> load_hostile();

// \\ \xHH \t \r \n \R{N,c}
std::string unescape(std::string_view text);

// Adds gtest failures for every mismatch between `result` and `expectation`.
void check_expectation(const ParseResult& result, std::string_view expectation);

// One line describing a result, for test logs and the report.
std::string describe(const ParseResult& result);

// gtest prints parameters with these (instead of a byte dump).
void PrintTo(const GoldenCase& c, std::ostream* os);
void PrintTo(const HostileCase& c, std::ostream* os);

// gtest parameter names: file stem and line number.
std::string case_name(const GoldenCase& c);

}  // namespace cgw::serial::test
