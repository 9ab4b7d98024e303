// The integrity stage's log lines: one per change, in words, with the numbers an installer needs
// (the monitor's angles and sigma against the committed ones, the disturbance's size).
#include "gateway/pipeline/integrity_log_text.hpp"

#include <gtest/gtest.h>

#include "calib/units.hpp"

namespace cgw::gateway {
namespace {

using calib::deg_to_rad;

calib::CalibrationReference committed() {
  calib::CalibrationReference r;
  r.misalignment = {deg_to_rad(1.0), deg_to_rad(-0.5)};
  r.radius = 20.0;
  r.plane_offset = 45.0;
  return r;
}

calib::MountEstimate estimate(double a, double b, double sa, double sb) {
  calib::MountEstimate e;
  e.misalignment = {deg_to_rad(a), deg_to_rad(b)};
  e.sigma_alpha_rad = deg_to_rad(sa);
  e.sigma_beta_rad = deg_to_rad(sb);
  return e;
}

TEST(IntegrityLogText, AShiftIsAWarningWithBothMountings) {
  IntegrityReport r;
  r.reference_known = true;
  r.mount.state = calib::MountState::shift_suspected;
  r.mount.magnetic = estimate(2.61, 0.68, 0.14, 0.12);
  r.mount.window_turning_deg = 4320.0;
  IntegrityChanges c;
  c.mount_state = true;
  const auto lines = integrity_log_lines(c, r, committed());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].severity, LogSeverity::warning);
  EXPECT_EQ(lines[0].text,
            "integrity: mount shift suspected: alpha 2.61 +- 0.14 deg, beta 0.68 +- 0.12 deg "
            "(committed 1.00, -0.50) after 4320 deg of turning; the heading is compensated with "
            "the committed mounting until a new calibration is committed");
}

TEST(IntegrityLogText, ConsistentAndUnknownAreInformation) {
  IntegrityReport r;
  r.mount.state = calib::MountState::consistent;
  r.mount.magnetic = estimate(1.02, -0.47, 0.1, 0.1);
  IntegrityChanges c;
  c.mount_state = true;
  auto lines = integrity_log_lines(c, r, committed());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].severity, LogSeverity::info);
  EXPECT_EQ(lines[0].text,
            "integrity: mount consistent with the committed calibration: alpha 1.02 +- 0.10 deg, "
            "beta -0.47 +- 0.10 deg (committed 1.00, -0.50)");
  r.mount.state = calib::MountState::unknown;
  lines = integrity_log_lines(c, r, committed());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].text, "integrity: mount unknown (not enough turning in the window yet)");
}

TEST(IntegrityLogText, ADisturbanceRaisedAndClearedWithItsSize) {
  IntegrityReport r;
  r.disturbance.disturbed = true;
  r.disturbance.magnitude_deviation = 4.93;
  r.disturbance.inclination_deviation_deg = -2.06;
  r.disturbance.heading_sigma_deg = 14.2;
  r.disturbance.disturbances = 3;
  IntegrityChanges c;
  c.disturbance = true;
  auto lines = integrity_log_lines(c, r, committed());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].severity, LogSeverity::warning);
  EXPECT_EQ(lines[0].text,
            "integrity: magnetic disturbance: field magnitude +4.9 uT, inclination -2.1 deg from "
            "the calibration's; heading 1-sigma 14.2 deg (disturbance 3)");
  r.disturbance.disturbed = false;
  r.disturbance.heading_sigma_deg = 0.95;
  lines = integrity_log_lines(c, r, committed());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].severity, LogSeverity::info);
  EXPECT_EQ(lines[0].text, "integrity: magnetic disturbance over; heading 1-sigma 0.9 deg");
}

TEST(IntegrityLogText, TwoChangesInOneSampleAreTwoLinesAndNoChangeIsNone) {
  IntegrityReport r;
  r.mount.state = calib::MountState::shift_suspected;
  r.mount.estimates_disagree = true;
  r.mount.magnetic = estimate(2.6, 0.7, 0.1, 0.1);
  r.mount.tilt = estimate(1.0, -0.5, 0.2, 0.2);
  IntegrityChanges c;
  c.mount_state = true;
  c.disagreement = true;
  const auto lines = integrity_log_lines(c, r, committed());
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[1].text.find("disagree: magnetic alpha 2.60"), std::string::npos)
      << lines[1].text;
  EXPECT_NE(lines[1].text.find("tilt alpha 1.00"), std::string::npos) << lines[1].text;
  EXPECT_TRUE(integrity_log_lines(IntegrityChanges{}, r, committed()).empty());
}

}  // namespace
}  // namespace cgw::gateway
