// The shipped J1939 DBC (dbc/compass_gateway_j1939.dbc) must be exactly what the J1939 catalog
// generates; it carries the J1939 attributes DBC tools expect; other addresses change only what
// they must.
#include "can/j1939/j1939_dbc.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "can/dbc_writer.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using namespace cgw::can::j1939;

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

bool has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

TEST(J1939Dbc, ShippedDbcIsWhatTheCatalogGenerates) {
  const std::string path = cgw::test::source_dir() + "/dbc/compass_gateway_j1939.dbc";
  const std::string file = read_file(path);
  ASSERT_FALSE(file.empty()) << "cannot read " << path;
  const std::string generated = j1939_dbc_text();
  EXPECT_TRUE(file == generated)
      << path << " differs from the DBC the J1939 catalog (can/j1939/j1939_catalog.hpp) "
      << "generates, at " << first_difference(file, generated) << "\n"
      << "Regenerate it from the source tree with:\n"
      << "  " << cgw::test::binary_dir()
      << "/bin/compass-decode --profile j1939 --print-dbc > dbc/compass_gateway_j1939.dbc\n"
      << "(or: cmake --build " << cgw::test::binary_dir() << " --target dbc-regenerate)";
}

TEST(J1939Dbc, CarriesTheJ1939Attributes) {
  const std::string dbc = j1939_dbc_text();
  EXPECT_TRUE(has(dbc, "BA_DEF_  \"ProtocolType\" STRING ;\n"));
  EXPECT_TRUE(has(dbc, "BA_ \"ProtocolType\" \"J1939\";\n"));
  EXPECT_TRUE(has(dbc,
                  "BA_DEF_ BO_  \"VFrameFormat\" ENUM  \"StandardCAN\",\"ExtendedCAN\","
                  "\"reserved\",\"J1939PG\";\n"));
  EXPECT_TRUE(has(dbc, "BA_DEF_DEF_  \"VFrameFormat\" \"J1939PG\";\n"));
  EXPECT_TRUE(has(dbc, "BA_DEF_ SG_  \"SPN\" INT 0 524287;\n"));
  // Every message is a J1939 PG (index 3), none a plain extended frame.
  std::size_t j1939pg = 0;
  for (std::size_t at = dbc.find("BA_ \"VFrameFormat\" BO_ "); at != std::string::npos;
       at = dbc.find("BA_ \"VFrameFormat\" BO_ ", at + 1)) {
    const std::string line = dbc.substr(at, dbc.find('\n', at) - at);
    EXPECT_EQ(line.substr(line.size() - 3), " 3;") << line;
    ++j1939pg;
  }
  EXPECT_EQ(j1939pg, kJ1939Catalog.size());
  // 0x18FEE880 with bit 31: 65256 from 0x80, priority 6.
  EXPECT_TRUE(has(dbc, "BO_ 2566842496 VehicleDirectionSpeed: 8 CompassGateway\n"));
  EXPECT_TRUE(has(dbc, "BA_ \"GenMsgCycleTime\" BO_ 2566842496 100;\n"));
  EXPECT_TRUE(has(dbc, "BA_ \"SPN\" SG_ 2566842496 CompassBearing 165;\n"));
  EXPECT_TRUE(has(dbc, "SG_ CompassBearing : 0|16@1+ (0.0078125,0) [0|501.99] \"deg\""));
  EXPECT_TRUE(has(dbc, "VAL_ 2566842496 CompassBearing 65535 \"NotAvailable\" ;\n"));
  // 0x0CF01380: 61459 from 0x80, priority 3.
  EXPECT_TRUE(has(dbc, "BO_ " + std::to_string(0x8CF01380u) + " SlopeSensorInformation:"));
  EXPECT_TRUE(has(dbc, "BA_ \"SPN\" SG_ " + std::to_string(0x8CF01380u) +
                           " RollAndPitchMeasurementLatency 3327;\n"));
  EXPECT_TRUE(has(dbc,
                  "PitchAndRollCompensated 0 \"No\" 1 \"Yes\" 2 \"Error\" 3 "
                  "\"NotAvailable\" ;"));
  // The native messages: Proprietary B from the gateway; the command pair on Proprietary A.
  EXPECT_TRUE(has(dbc, "BO_ " + std::to_string(0x8CFF4080u) + " CompassHeading: 8"));
  EXPECT_TRUE(has(dbc, "BO_ " + std::to_string(0x98FF4780u) + " GatewayHealth: 8"));
  EXPECT_TRUE(has(dbc, "BO_ " + std::to_string(0x98EF80F9u) + " GatewayCommand: 8 ServiceTool"));
  EXPECT_TRUE(
      has(dbc, "BO_ " + std::to_string(0x98EFF980u) + " GatewayCommandAck: 8 CompassGateway"));
  EXPECT_FALSE(has(dbc, "BA_ \"SPN\" SG_ " + std::to_string(0x8CFF4080u)));  // no SPNs there
  // DM1/DM2 are not described, and the comment says why.
  EXPECT_FALSE(has(dbc, " DM1:"));
  EXPECT_TRUE(has(dbc, "DM1 (65226) and DM2 (65227) are not described"));
}

TEST(J1939Dbc, OtherAddresses) {
  const std::string dbc = j1939_dbc_text(0x10, 0x20);
  EXPECT_TRUE(has(dbc, "BO_ " + std::to_string(0x98FEE810u) + " VehicleDirectionSpeed:"));
  EXPECT_TRUE(has(dbc, "BO_ " + std::to_string(0x98EF1020u) + " GatewayCommand:"));
  EXPECT_TRUE(has(dbc, "BO_ " + std::to_string(0x98EF2010u) + " GatewayCommandAck:"));
  EXPECT_TRUE(has(dbc, "source address 16 (0x10)"));
  EXPECT_FALSE(has(dbc, "2566842496"));
  EXPECT_EQ(j1939_dbc_can_id(j1939_message_spec(J1939MessageKind::gateway_command), 0x10, 0x20),
            0x18EF1020u | CAN_EFF_FLAG);
  EXPECT_THROW(j1939_dbc_text(0x30, 0x30), std::invalid_argument);
}

TEST(J1939Dbc, OtherDbcsAreUnchanged) {
  const std::string native = cgw::can::dbc_text(cgw::can::default_scheme(false));
  EXPECT_FALSE(has(native, "J1939PG"));
  EXPECT_FALSE(has(native, "ProtocolType"));
}

}  // namespace
