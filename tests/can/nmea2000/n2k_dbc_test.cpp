// The shipped NMEA 2000 DBC (dbc/compass_gateway_nmea2000.dbc) must be exactly what the NMEA 2000
// catalog generates; other addresses and manufacturer codes change only what they must.
#include "can/nmea2000/n2k_dbc.hpp"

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

TEST(N2kDbc, ShippedDbcIsWhatTheCatalogGenerates) {
  const std::string path = cgw::test::source_dir() + "/dbc/compass_gateway_nmea2000.dbc";
  const std::string file = read_file(path);
  ASSERT_FALSE(file.empty()) << "cannot read " << path;
  const std::string generated = cgw::can::n2k::n2k_dbc_text();
  EXPECT_TRUE(file == generated)
      << path << " differs from the DBC the NMEA 2000 catalog (can/nmea2000/n2k_catalog.hpp) "
      << "generates, at " << first_difference(file, generated) << "\n"
      << "Regenerate it from the source tree with:\n"
      << "  " << cgw::test::binary_dir()
      << "/bin/compass-decode --profile nmea2000 --print-dbc > "
         "dbc/compass_gateway_nmea2000.dbc\n"
      << "(or: cmake --build " << cgw::test::binary_dir() << " --target dbc-regenerate)";
}

TEST(N2kDbc, DescribesTheSingleFramePgnsAsExtendedFrames) {
  const std::string dbc = cgw::can::n2k::n2k_dbc_text();
  // DBC ids carry bit 31 for 29-bit frames: 0x89F11223 = 127250 from 0x23.
  EXPECT_NE(dbc.find("BO_ 2314277411 VesselHeading: 8 CompassGateway"), std::string::npos);
  EXPECT_NE(dbc.find("BO_ 2565809145 CalibrationCommand: 8 ServiceTool"), std::string::npos);
  EXPECT_NE(dbc.find("BA_DEF_DEF_  \"VFrameFormat\" \"ExtendedCAN\";"), std::string::npos);
  EXPECT_NE(dbc.find("BA_ \"VFrameFormat\" BO_ 2314277411 1;"), std::string::npos);
  EXPECT_NE(dbc.find("BA_ \"GenMsgCycleTime\" BO_ 2314277411 100;"), std::string::npos);
  EXPECT_NE(dbc.find("VAL_ 2314277411 Reference 0 \"True\" 1 \"Magnetic\" 2 \"Error\" 3 "
                     "\"NotAvailable\" ;"),
            std::string::npos);
  EXPECT_NE(dbc.find("cannot be described in a DBC"), std::string::npos);
  EXPECT_EQ(dbc.find("ProductInformation"), std::string::npos);
  EXPECT_EQ(dbc.find("Heartbeat"), std::string::npos);
}

TEST(N2kDbc, OtherAddressesAndManufacturerCode) {
  const std::string dbc = cgw::can::n2k::n2k_dbc_text(0x10, 0x80, 1234);
  // 127250 from 0x10; the command from 0x80 to 0x10; the ack from 0x10 to 0x80.
  EXPECT_NE(dbc.find("BO_ " + std::to_string(0x89F11210u) + " VesselHeading:"), std::string::npos);
  EXPECT_NE(dbc.find("BO_ " + std::to_string(0x98EF1080u) + " CalibrationCommand:"),
            std::string::npos);
  EXPECT_NE(dbc.find("BO_ " + std::to_string(0x98EF8010u) + " CalibrationCommandAck:"),
            std::string::npos);
  EXPECT_NE(dbc.find("SG_ ManufacturerCode : 0|11@1+ (1,0) [1234|1234]"), std::string::npos);
  EXPECT_EQ(dbc.find("[2046|2046]"), std::string::npos);
}

TEST(N2kDbc, NativeDbcIsUnchangedByTheGenericWriter) {
  // The native file is checked byte for byte by DbcDrift; here: it still says what it is.
  const std::string native = cgw::can::dbc_text(cgw::can::default_scheme(false));
  EXPECT_EQ(native.rfind("VERSION \"compass-gateway native protocol 2\"", 0), 0u);
  EXPECT_NE(native.find("BA_DEF_DEF_  \"VFrameFormat\" \"StandardCAN\";"), std::string::npos);
}

}  // namespace
