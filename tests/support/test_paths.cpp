#include "tests/support/test_paths.hpp"

namespace cgw::test {

const std::string& source_dir() {
  static const std::string dir = CGW_SOURCE_DIR;
  return dir;
}

const std::string& binary_dir() {
  static const std::string dir = CGW_BINARY_DIR;
  return dir;
}

const std::string& program_emulator() {
  static const std::string emulator = CGW_TEST_EMULATOR;
  return emulator;
}

}  // namespace cgw::test
