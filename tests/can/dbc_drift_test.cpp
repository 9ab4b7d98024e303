// The shipped DBC (dbc/compass_gateway.dbc) must be exactly what the message catalog generates:
// otherwise a tool reading the file would decode frames differently from how we encode them.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "can/dbc_writer.hpp"
#include "tests/support/test_paths.hpp"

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
  const std::string path = cgw::test::source_dir() + "/dbc/compass_gateway.dbc";
  const std::string file = read_file(path);
  ASSERT_FALSE(file.empty()) << "cannot read " << path;
  const std::string generated = cgw::can::dbc_text(cgw::can::default_scheme(false));
  EXPECT_TRUE(file == generated)
      << path << " differs from the DBC the message catalog (can/message_catalog.hpp) generates, "
      << "at " << first_difference(file, generated) << "\n"
      << "Regenerate it from the source tree with:\n"
      << "  cmake --build " << cgw::test::binary_dir() << " --target compass-decode && "
      << cgw::test::binary_dir() << "/bin/compass-decode --print-dbc > dbc/compass_gateway.dbc\n"
      << "(or: cmake --build " << cgw::test::binary_dir() << " --target dbc-regenerate)";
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
  // The 29-bit command pair on Proprietary A between node 0x23 and the tool: 0x18EF23F9 and
  // 0x18EFF923 (| 0x80000000), another tool address on request.
  EXPECT_NE(ext.find("BO_ " + std::to_string(0x98EF23F9u) + " GatewayCommand: 8 ServiceTool"),
            std::string::npos);
  EXPECT_NE(ext.find("BO_ " + std::to_string(0x98EFF923u) + " GatewayCommandAck: 8 CompassGateway"),
            std::string::npos);
  const std::string tool22 = cgw::can::dbc_text(cgw::can::default_scheme(true, 0x23), 0x22);
  EXPECT_NE(tool22.find("BO_ " + std::to_string(0x98EF2322u) + " GatewayCommand: 8 ServiceTool"),
            std::string::npos);
  EXPECT_NE(tool22.find("here at address 34"), std::string::npos);
  // The new messages on 0xFF48/0xFF49.
  EXPECT_NE(ext.find("BO_ " + std::to_string(0x98FF4823u) + " GatewayCounters: 8 CompassGateway"),
            std::string::npos);
  EXPECT_NE(ext.find("BO_ " + std::to_string(0x98FF4923u) + " GatewayDrops: 8 CompassGateway"),
            std::string::npos);
}

// A cumulative counter has no not-available value: no NotAvailable VAL_ entry, no
// GenSigStartValue (the default 0), and its comment says so instead of naming a raw value.
TEST(DbcDrift, CumulativeCountersHaveNoNotAvailableValue) {
  const std::string dbc = cgw::can::dbc_text(cgw::can::default_scheme(false, 0));
  EXPECT_EQ(dbc.find("VAL_ 1408 "), std::string::npos);
  EXPECT_EQ(dbc.find("VAL_ 1424 "), std::string::npos);
  EXPECT_EQ(dbc.find("SG_ 1408 SerialLinesAccepted 4294967295"), std::string::npos);
  EXPECT_EQ(dbc.find("\"GenSigStartValue\" SG_ 1424 "), std::string::npos);
  EXPECT_NE(dbc.find(" SG_ SerialLinesAccepted : 0|32@1+ (1,0) [0|4294967295] \"\" ServiceTool"),
            std::string::npos);
  const std::size_t cm = dbc.find("CM_ SG_ 1424 CanRxDroppedKernel ");
  ASSERT_NE(cm, std::string::npos);
  const std::string line = dbc.substr(cm, dbc.find('\n', cm) - cm);
  EXPECT_NE(line.find("Values wrap around modulo 65536. No not-available value"), std::string::npos)
      << line;
  EXPECT_EQ(line.find("Not available: raw"), std::string::npos) << line;
  // GatewayHealth keeps its own.
  EXPECT_NE(dbc.find("VAL_ 1392 SerialLinesAccepted 255 \"NotAvailable\" ;"), std::string::npos);
}

}  // namespace
