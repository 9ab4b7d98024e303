// The shipped DBC (dbc/compass_gateway.dbc) must be exactly what the message catalog generates:
// otherwise a tool reading the file would decode frames differently from how we encode them.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "can/dbc_writer.hpp"

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The first line where the two texts differ, for a readable failure.
std::string first_difference(const std::string& file, const std::string& generated) {
  std::istringstream a(file), b(generated);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(a, la));
    const bool gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) return "(only line endings differ)";
    if (!ga || !gb || la != lb) {
      return "line " + std::to_string(line) + ":\n  file:      " + (ga ? la : "<end>") +
             "\n  generated: " + (gb ? lb : "<end>");
    }
  }
}

TEST(DbcDrift, ShippedDbcIsWhatTheCatalogGenerates) {
  const std::string path = CGW_SOURCE_DIR "/dbc/compass_gateway.dbc";
  const std::string file = read_file(path);
  ASSERT_FALSE(file.empty()) << "cannot read " << path;
  const std::string generated = cgw::can::dbc_text(cgw::can::default_scheme(false));
  EXPECT_TRUE(file == generated)
      << path << " differs from the DBC the message catalog (can/message_catalog.hpp) generates, "
      << "at " << first_difference(file, generated) << "\n"
      << "Regenerate it from the source tree with:\n"
      << "  cmake --build " CGW_BINARY_DIR " --target compass-decode && " CGW_BINARY_DIR
         "/bin/compass-decode --print-dbc > dbc/compass_gateway.dbc\n"
      << "(or: cmake --build " CGW_BINARY_DIR " --target dbc-regenerate)";
}

TEST(DbcDrift, OtherSchemesOnlyChangeIdentifiers) {
  const std::string std0 = cgw::can::dbc_text(cgw::can::default_scheme(false, 0));
  const std::string std3 = cgw::can::dbc_text(cgw::can::default_scheme(false, 3));
  EXPECT_NE(std0.find("BO_ 1280 CompassHeading: 8 CompassGateway"), std::string::npos);
  EXPECT_NE(std3.find("BO_ 1283 CompassHeading: 8 CompassGateway"), std::string::npos);
  const std::string ext = cgw::can::dbc_text(cgw::can::default_scheme(true, 0x23));
  // DBC marks extended IDs with bit 31: 0x18FF4023 | 0x80000000.
  EXPECT_NE(ext.find("BO_ 2566864931 CompassHeading: 8 CompassGateway"), std::string::npos);
  EXPECT_NE(ext.find("BA_ \"VFrameFormat\" BO_ 2566864931 1;"), std::string::npos);
}

}  // namespace
