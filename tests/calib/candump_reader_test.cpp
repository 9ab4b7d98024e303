// compass-calibrate's candump -L reader: CompassFieldRaw frames of the chosen node are the
// samples, everything else is counted and skipped; detection of a candump log.
#include "tools/compass-calibrate/candump_reader.hpp"

#include <sstream>

#include <gtest/gtest.h>

#include "can/candump_format.hpp"
#include "can/j1939/j1939_id.hpp"
#include "can/j1939/native_payloads.hpp"
#include "can/messages.hpp"
#include "can/nmea2000/proprietary.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"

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

// --profile nmea2000 / j1939: CompassFieldRaw on 65282 (with the gateway's manufacturer code)
// and on Proprietary B 0xFF42, of the gateway's source address only.
TEST(CandumpReader, TakesTheRawFieldOfTheNmea2000AndJ1939Profiles) {
  std::string n2k_log;
  const can::n2k::N2kRoute gw{35, 255, std::nullopt};
  n2k_log += log_line(5.0, can::n2k::encode(can::CompassFieldRawMsg{1.5, -2.25, 40.0, 0}, gw));
  n2k_log += log_line(5.1, can::n2k::encode(can::CompassFieldRawMsg{9.0, 9.0, 9.0, 0}, gw, 137));
  n2k_log += log_line(5.1, can::n2k::encode(can::CompassFieldRawMsg{9.0, 9.0, 9.0, 0},
                                            can::n2k::N2kRoute{36, 255, std::nullopt}));
  n2k_log += log_line(5.2, can::n2k::encode(can::CompassFieldMsg{1.0, 2.0, 3.0, 0}, gw));
  std::istringstream n2k_in(n2k_log);
  const auto n2k = ctl::make_nmea2000_profile(35, 2046);
  const auto a = read_candump_swing(n2k_in, *n2k);
  ASSERT_EQ(a.data.samples.size(), 1u);
  EXPECT_NEAR(a.data.samples[0].field_sensor.y(), -2.25, 1e-9);
  EXPECT_EQ(a.other_frames, 3u);

  const auto raw = [](std::uint8_t source, const can::CompassFieldRawMsg& m) {
    return can::j1939::make_frame({6, can::j1939::kPgnCompassFieldRaw, source, 255},
                                  can::j1939::native_payload(m));
  };
  std::string j_log = log_line(7.0, raw(128, {3.0, 4.0, 41.5, 1}));
  j_log += log_line(7.1, raw(129, {9.0, 9.0, 9.0, 1}));
  j_log += log_line(7.2, raw(128, {-3.0, 4.5, 41.0, 2}));
  std::istringstream j_in(j_log);
  const auto j = ctl::make_j1939_profile(128, 2046);
  const auto b = read_candump_swing(j_in, *j);
  ASSERT_EQ(b.data.samples.size(), 2u);
  EXPECT_NEAR(b.data.samples[1].field_sensor.x(), -3.0, 1e-9);
  EXPECT_NEAR(*b.data.samples[1].time_s, 0.2, 1e-6);
}

}  // namespace
}  // namespace cgw::calib::cli
