// compass-calibrate's CSV reader: the format rules of docs/calibration.md.
#include "tools/compass-calibrate/csv_reader.hpp"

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

}  // namespace
}  // namespace cgw::calib::cli
