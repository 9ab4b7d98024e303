// compass-calibrate's CSV reader: the format rules of docs/calibration.md.
#include "tools/compass-calibrate/csv_reader.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace cgw::calib::cli {
namespace {

TEST(CsvReader, ReadsRequiredAndOptionalColumnsInAnyOrderCaseInsensitively) {
  const auto r = read_calibration_csv(
      "# comment\n\n  Ref_Heading , MZ, t, my, mx, roll, pitch, az, ay, ax, extra\r\n"
      "12.5, 45, 0.25, -3, +20, 1.5, -2, -1, 0, 0.02, whatever\r\n",
      false);
  ASSERT_TRUE(r.ok) << r.error.message;
  ASSERT_EQ(r.data.samples.size(), 1u);
  const CalibrationSample& s = r.data.samples[0];
  EXPECT_EQ(s.field_sensor, Eigen::Vector3d(20.0, -3.0, 45.0));
  EXPECT_EQ(s.time_s, 0.25);
  EXPECT_EQ(s.pitch_sensor_deg, -2.0);
  EXPECT_EQ(s.roll_sensor_deg, 1.5);
  ASSERT_TRUE(s.accel_sensor);
  EXPECT_EQ(*s.accel_sensor, Eigen::Vector3d(0.02, 0.0, -1.0));
  EXPECT_EQ(s.ref_heading_magnetic_deg, 12.5);
}

TEST(CsvReader, EmptyOptionalFieldIsAbsentButEmptyRequiredFieldIsAnError) {
  auto r = read_calibration_csv("mx,my,mz,ref_heading\n1,2,3,\n1,2,3,90\n", false);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.data.samples[0].ref_heading_magnetic_deg.has_value());
  EXPECT_EQ(r.data.samples[1].ref_heading_magnetic_deg, 90.0);
  r = read_calibration_csv("mx,my,mz\n1,,3\n", false);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.line, 2u);
  EXPECT_EQ(r.error.column, 2u);
}

TEST(CsvReader, PitchWithoutRollIsNotATilt) {
  const auto r = read_calibration_csv("mx,my,mz,pitch\n1,2,3,4\n", false);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.data.samples[0].pitch_sensor_deg.has_value());
}

TEST(CsvReader, ErrorsNameLineAndColumn) {
  struct Case {
    const char* text;
    std::size_t line, column;
    const char* needle;
  };
  for (const Case& c : {
           Case{"mx,my,mz\n1,2,3\n1,2\n", 3, 3, "found 2"},
           Case{"mx,my,mz\n1,2,3,4\n", 2, 4, "found 4"},
           Case{"# c\nmx,my,mz\n1,2,1e\n", 3, 3, "not a number"},
           Case{"mx,my,mz\nnan,2,3\n", 2, 1, "not finite"},
           Case{"mx,my,mz\n1,-inf,3\n", 2, 2, "not finite"},
           Case{"mx,my,mz\n1,0x10,3\n", 2, 2, "not a number"},
           Case{"mx,my,mz\n1,2,1e400\n", 2, 3, "out of the range"},
           Case{"mx,mx,mz\n", 1, 2, "duplicate column"},
           Case{"mx,my\n1,2\n", 1, 0, "'mz'"},
       }) {
    const auto r = read_calibration_csv(c.text, false);
    ASSERT_FALSE(r.ok) << c.text;
    EXPECT_EQ(r.error.line, c.line) << c.text;
    EXPECT_EQ(r.error.column, c.column) << c.text;
    EXPECT_NE(r.error.message.find(c.needle), std::string::npos) << r.error.message;
    EXPECT_EQ(r.error.message.rfind("line " + std::to_string(c.line), 0), 0u) << r.error.message;
  }
}

TEST(CsvReader, SkipInvalidCountsAndKeepsTheGoodRows) {
  const auto r = read_calibration_csv("mx,my,mz\n1,2,3\n1,2\nx,2,3\n4,5,6\n", true);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.data.samples.size(), 2u);
  EXPECT_EQ(r.data.skipped_rows, 2u);
  ASSERT_EQ(r.data.skipped.size(), 2u);
  EXPECT_EQ(r.data.skipped[0].line, 3u);
  EXPECT_EQ(r.data.skipped[1].line, 4u);
}

TEST(CsvReader, NoHeaderIsAnError) {
  const auto r = read_calibration_csv("# only comments\n\n", false);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.message.find("no header"), std::string::npos);
}

// The complete messages, byte for byte as compass-calibrate has always printed them (after
// "compass-calibrate: FILE: "), through text in memory and through a stream.
TEST(CsvReader, ErrorMessagesAreExact) {
  struct Case {
    const char* text;
    std::size_t line, column;
    const char* message;
  };
  for (const Case& c : {
           Case{"mx,my,mz\n1,2\n", 2, 3,
                "line 2, column 3: expected 3 fields (as in the header), found 2"},
           Case{"mx,my,mz\n1,2,3,4\n", 2, 4,
                "line 2, column 4: expected 3 fields (as in the header), found 4"},
           Case{"mx,my,mz\n1,2,3,\n", 2, 4,
                "line 2, column 4: expected 3 fields (as in the header), found 4"},
           Case{"mx,my,mz,t\n1,2,3\n", 2, 4,
                "line 2, column 4: expected 4 fields (as in the header), found 3"},
           Case{"mx,my,mz\n1,abc,3\n", 2, 2, "line 2, column 2: 'my' value 'abc' is not a number"},
           Case{"mx,my,mz\n1, 4x5.0 ,3\n", 2, 2,
                "line 2, column 2: 'my' value '4x5.0' is not a number"},
           Case{"mx,my,mz\n1,2,1.5e\n", 2, 3,
                "line 2, column 3: 'mz' value '1.5e' is not a number"},
           Case{"mx,my,mz\n1,++2,3\n", 2, 2, "line 2, column 2: 'my' value '++2' is not a number"},
           Case{"mx,my,mz\nnan,2,3\n", 2, 1, "line 2, column 1: 'mx' value 'nan' is not finite"},
           Case{"mx,my,mz\n1,+inf,3\n", 2, 2, "line 2, column 2: 'my' value '+inf' is not finite"},
           Case{"mx,my,mz\n1,2,1e400\n", 2, 3,
                "line 2, column 3: 'mz' value '1e400' is out of the range of a double"},
           Case{"mx,my,mz\n1,,3\n", 2, 2, "line 2, column 2: 'my' is empty (required)"},
           Case{"mx,my,mz\n1,  ,3\n", 2, 2, "line 2, column 2: 'my' is empty (required)"},
           Case{"mx,my,mz,t\n1,2,3,x\n", 2, 4, "line 2, column 4: 't' value 'x' is not a number"},
           Case{"mx,my,mz,ref_heading\n1,2,3,inf\n", 2, 4,
                "line 2, column 4: 'ref_heading' value 'inf' is not finite"},
           // Values are checked in the order mx, my, mz, t, pitch, roll, ax, ay, az, ref_heading,
           // not in the order of the fields: 'my' (column 3) is reported before 't' (column 1).
           Case{"t,mx,my,mz\nx,1,y,3\n", 2, 3, "line 2, column 3: 'my' value 'y' is not a number"},
           Case{"mx,my,mz\r\n1,2,x\r\n", 2, 3, "line 2, column 3: 'mz' value 'x' is not a number"},
           // Physical lines: comments and blank lines count.
           Case{"# c\n\nmx,my,mz\n\n# c\n1,2\n", 6, 3,
                "line 6, column 3: expected 3 fields (as in the header), found 2"},
           Case{"mx,my,mz\n1,2,3\n4,5,x", 3, 3, "line 3, column 3: 'mz' value 'x' is not a number"},
           Case{"mx,my\n1,2\n", 1, 0,
                "line 1: header lacks the required column 'mz' (need mx, my, mz)"},
           Case{"\n# c\nt,mz,my\n", 3, 0,
                "line 3: header lacks the required column 'mx' (need mx, my, mz)"},
           Case{"mx,MX,my,mz\n", 1, 2, "line 1, column 2: duplicate column 'mx'"},
           Case{" Mx , my ,mz, T ,t\n", 1, 5, "line 1, column 5: duplicate column 't'"},
           Case{"# only comments\n\n", 0, 0,
                "no header row (expected a line naming the columns, e.g. 'mx,my,mz')"},
           Case{"", 0, 0, "no header row (expected a line naming the columns, e.g. 'mx,my,mz')"},
       }) {
    const auto r = read_calibration_csv(c.text, false);
    ASSERT_FALSE(r.ok) << c.text;
    EXPECT_EQ(r.error.message, c.message) << c.text;
    EXPECT_EQ(r.error.line, c.line) << c.text;
    EXPECT_EQ(r.error.column, c.column) << c.text;
    std::istringstream in(c.text);
    const auto s = read_calibration_csv(in, false);
    EXPECT_FALSE(s.ok);
    EXPECT_EQ(s.error.message, c.message) << "from a stream: " << c.text;
  }
}

TEST(CsvReader, SkippedRowsKeepTheirMessages) {
  const auto r = read_calibration_csv("mx,my,mz\n1,2\n1,abc,3\n1,2,nan\n4,5,6\n", true);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.data.skipped.size(), 3u);
  EXPECT_EQ(r.data.skipped[0].message,
            "line 2, column 3: expected 3 fields (as in the header), found 2");
  EXPECT_EQ(r.data.skipped[1].message, "line 3, column 2: 'my' value 'abc' is not a number");
  EXPECT_EQ(r.data.skipped[2].message, "line 4, column 3: 'mz' value 'nan' is not finite");
  ASSERT_EQ(r.data.samples.size(), 1u);
  EXPECT_EQ(r.data.samples[0].field_sensor, Eigen::Vector3d(4.0, 5.0, 6.0));
}

TEST(CsvReader, LineEndingsBlankLinesAndWhitespace) {
  // CRLF, a bare CR line (blank), whitespace lines, tabs and spaces around fields, comments
  // between rows, and a last row without a newline.
  const auto r = read_calibration_csv(
      "\r\n# comment\r\n MX\t,My, mz \r\n1.5,\t-2 ,3\r\n\r\n   \n\t\n# 9,9,9\n4,5,6\r\n"
      "\r\n7, 8,9",
      false);
  ASSERT_TRUE(r.ok) << r.error.message;
  ASSERT_EQ(r.data.samples.size(), 3u);
  EXPECT_EQ(r.data.samples[0].field_sensor, Eigen::Vector3d(1.5, -2.0, 3.0));
  EXPECT_EQ(r.data.samples[1].field_sensor, Eigen::Vector3d(4.0, 5.0, 6.0));
  EXPECT_EQ(r.data.samples[2].field_sensor, Eigen::Vector3d(7.0, 8.0, 9.0));
  EXPECT_FALSE(r.data.samples[0].time_s.has_value());
}

TEST(CsvReader, NumberForms) {
  // What from_chars accepts, with one leading '+' allowed; the fast decimal path must agree.
  const auto r = read_calibration_csv(
      "mx,my,mz\n+1.25,-0.5,1e3\n.5,5.,-.25\n-0,0.0000000000000000000001,9007199254740993\n"
      "12345678901234567890,2.5E-3,+0.1\n",
      false);
  ASSERT_TRUE(r.ok) << r.error.message;
  ASSERT_EQ(r.data.samples.size(), 4u);
  EXPECT_EQ(r.data.samples[0].field_sensor, Eigen::Vector3d(1.25, -0.5, 1000.0));
  EXPECT_EQ(r.data.samples[1].field_sensor, Eigen::Vector3d(0.5, 5.0, -0.25));
  EXPECT_TRUE(std::signbit(r.data.samples[2].field_sensor.x()));
  EXPECT_EQ(r.data.samples[2].field_sensor.y(), 1e-22);
  EXPECT_EQ(r.data.samples[2].field_sensor.z(), 9007199254740992.0);  // nearest double
  EXPECT_EQ(r.data.samples[3].field_sensor, Eigen::Vector3d(12345678901234567890.0, 2.5e-3, 0.1));
}

TEST(CsvReader, StreamAndTextGiveTheSameSamples) {
  std::string text = "t,mx,my,mz,pitch,roll,ref_heading\n";
  for (int i = 0; i < 1000; ++i) {
    text += std::to_string(i * 0.125) + "," + std::to_string(20.0 + i * 1e-3) + ",-3.25," +
            std::to_string(45.0 - i * 1e-4) + ",-1.2,-2.1," + std::to_string(i % 360) + "\n";
  }
  const auto a = read_calibration_csv(text, false);
  std::istringstream in(text);
  const auto b = read_calibration_csv(in, false);
  ASSERT_TRUE(a.ok && b.ok);
  ASSERT_EQ(a.data.samples.size(), 1000u);
  ASSERT_EQ(b.data.samples.size(), 1000u);
  for (std::size_t i = 0; i < 1000; ++i) {
    EXPECT_EQ(a.data.samples[i].field_sensor, b.data.samples[i].field_sensor);
    EXPECT_EQ(a.data.samples[i].time_s, b.data.samples[i].time_s);
    EXPECT_EQ(a.data.samples[i].ref_heading_magnetic_deg,
              b.data.samples[i].ref_heading_magnetic_deg);
  }
}

// The sample vector is sized once from the input (issue 12): no regrowth, little to spare.
TEST(CsvReader, SamplesAreReservedFromTheInputSize) {
  std::string text = "# a log\nmx,my,mz\n";
  for (int i = 0; i < 100000; ++i)
    text += "20.1234,-3.5678,45.0123\n";
  const auto r = read_calibration_csv(text, false);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.data.samples.size(), 100000u);
  EXPECT_LE(r.data.samples.capacity(), 100000u * 9 / 8 + 64);  // doubling would give 131072
  std::istringstream in(text);
  const auto s = read_calibration_csv(in, false);
  ASSERT_TRUE(s.ok);
  EXPECT_LE(s.data.samples.capacity(), 100000u * 9 / 8 + 64);
}

}  // namespace
}  // namespace cgw::calib::cli
