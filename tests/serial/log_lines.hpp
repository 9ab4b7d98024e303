// The lines of a captured log in tests/data/serial/logs/ (excerpts of public logs, each file
// naming its source in its # comment lines), in order, comments and empty lines left out.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "tests/support/test_paths.hpp"

namespace cgw::serial::test {

inline std::vector<std::string> log_lines(const std::string& name) {
  std::ifstream in(cgw::test::source_dir() + "/tests/data/serial/logs/" + name);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    lines.push_back(line);
  }
  return lines;
}

}  // namespace cgw::serial::test
