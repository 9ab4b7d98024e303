// compass-calibrate's candump -L reader: CompassFieldRaw frames of the chosen node are the
// samples, everything else is counted and skipped; detection of a candump log.
#include "tools/compass-calibrate/candump_reader.hpp"

#include <sstream>

#include <gtest/gtest.h>

#include "can/candump_format.hpp"
#include "can/messages.hpp"

namespace cgw::calib::cli {
namespace {

std::string log_line(double t, const can_frame& f) {
  char ts[32];
  std::snprintf(ts, sizeof ts, "(%.6f)", t);
  return std::string(ts) + " can0 " + can::format_log_frame(f) + "\n";
}

TEST(CandumpReader, TakesTheRawFieldFramesOfTheNode) {
  const auto ids = can::default_scheme(false, 2);
  std::string log = "# a comment is no frame\n\n";
  log += log_line(100.0, can::encode(can::CompassFieldRawMsg{1.5, -2.25, 40.0, 0}, ids));
  log += log_line(100.1, can::encode(can::CompassFieldMsg{1.0, 2.0, 3.0, 0}, ids));
  log += log_line(
      100.1, can::encode(can::CompassFieldRawMsg{9.0, 9.0, 9.0, 0}, can::default_scheme(false, 3)));
  log += log_line(100.2, can::encode(can::CompassFieldRawMsg{std::nullopt, 1.0, 1.0, 1}, ids));
  log += log_line(100.3, can::encode(can::CompassFieldRawMsg{-3.0, 4.0, 41.5, 2}, ids));
  log += "garbage\n";
  std::istringstream in(log);
  const auto swing = read_candump_swing(in, ids);
  ASSERT_EQ(swing.data.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(swing.data.samples[0].field_sensor.x(), 1.5);
  EXPECT_DOUBLE_EQ(swing.data.samples[0].field_sensor.y(), -2.25);
  EXPECT_DOUBLE_EQ(swing.data.samples[1].field_sensor.z(), 41.5);
  EXPECT_DOUBLE_EQ(*swing.data.samples[0].time_s, 0.0);
  EXPECT_NEAR(*swing.data.samples[1].time_s, 0.3, 1e-9);
  EXPECT_EQ(swing.data.skipped_rows, 1u);
  EXPECT_EQ(swing.other_frames, 2u);
  EXPECT_EQ(swing.unparsable, 1u);  // the garbage (a comment reads as blank)
}

TEST(CandumpReader, ExtendedIdsAndDetection) {
  const auto ids = can::default_scheme(true, 0x23);
  const std::string line =
      log_line(5.0, can::encode(can::CompassFieldRawMsg{1.0, 2.0, 3.0, 0}, ids));
  std::istringstream in(line);
  EXPECT_EQ(read_candump_swing(in, ids).data.samples.size(), 1u);
  std::istringstream again(line);
  EXPECT_EQ(read_candump_swing(again, can::default_scheme(false, 0)).data.samples.size(), 0u);
  EXPECT_TRUE(looks_like_candump_log(line.substr(0, line.size() - 1)));
  EXPECT_FALSE(looks_like_candump_log("t,mx,my,mz"));
  EXPECT_FALSE(looks_like_candump_log("(not a frame"));
}

}  // namespace
}  // namespace cgw::calib::cli
