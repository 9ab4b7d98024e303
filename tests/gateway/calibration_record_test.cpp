// The calibration record keeps what the integrity monitors need from the swing: a commit of a
// result carries its field geometry, and the monitors' reference from the record is the one
// calib builds from the result itself.
#include "gateway/calibration/calibration_record.hpp"

#include <gtest/gtest.h>

#include "calib/calibration_reference.hpp"
#include "calib/misalignment.hpp"

namespace cgw::gateway {
namespace {

calib::CalibrationResult swing_result() {
  calib::CalibrationResult r;
  r.quality = calib::Quality::good;
  r.misalignment = {0.021, -0.013};
  r.sigma_alpha_rad = 2.1e-4;
  r.sigma_beta_rad = 1.7e-4;
  r.samples = 720;
  r.coverage_deg = 359.0;
  r.radius = 19.6;
  r.plane_offset = 43.8;
  r.noise_sigma = 0.11;
  r.circle_centre_sensor = {0.9, -0.6, 43.7};
  return r;
}

TEST(CalibrationRecord, ACommitKeepsTheSwingGeometryForTheMonitors) {
  const calib::CalibrationResult result = swing_result();
  const CalibrationRecord rec = make_record(result, {"hmr3300", "sensor-1"});
  ASSERT_TRUE(rec.swing);
  EXPECT_EQ(rec.swing->radius_uT, 19.6);
  EXPECT_EQ(rec.swing->plane_offset_uT, 43.8);
  EXPECT_EQ(rec.swing->noise_sigma_uT, 0.11);
  EXPECT_EQ(rec.swing->circle_centre_sensor_uT, result.circle_centre_sensor);

  const auto from_record = integrity_reference(rec);
  ASSERT_TRUE(from_record);
  const calib::CalibrationReference direct = calib::calibration_reference(result);
  EXPECT_EQ(from_record->misalignment, direct.misalignment);
  EXPECT_EQ(from_record->sigma_alpha_rad, direct.sigma_alpha_rad);
  EXPECT_EQ(from_record->sigma_beta_rad, direct.sigma_beta_rad);
  EXPECT_EQ(from_record->circle_centre_sensor, direct.circle_centre_sensor);
  EXPECT_EQ(from_record->radius, direct.radius);
  EXPECT_EQ(from_record->plane_offset, direct.plane_offset);
  EXPECT_EQ(from_record->noise_sigma, direct.noise_sigma);
  EXPECT_DOUBLE_EQ(from_record->magnitude(), direct.magnitude());
}

TEST(CalibrationRecord, WithoutAFittedCircleThereIsNothingToMonitorWith) {
  calib::CalibrationResult result = swing_result();
  result.radius = 0.0;
  const CalibrationRecord rec = make_record(result, {"hmr3300", "sensor-1"});
  EXPECT_FALSE(rec.swing);
  EXPECT_FALSE(integrity_reference(rec));

  CalibrationRecord damaged = make_record(swing_result(), {"hmr3300", "sensor-1"});
  damaged.swing->radius_uT = -1.0;
  EXPECT_FALSE(integrity_reference(damaged));
}

TEST(CalibrationRecord, TheSwingGeometryTakesPartInEquality) {
  const CalibrationRecord a = make_record(swing_result(), {"hmr3300", "sensor-1"});
  CalibrationRecord b = a;
  EXPECT_EQ(a, b);
  b.swing->noise_sigma_uT = 0.12;
  EXPECT_FALSE(a == b);
  b.swing.reset();
  EXPECT_FALSE(a == b);
}

TEST(CalibrationRecord, TheMonitorsRecordKeepsTheIronAndMovesTheCircleCentreWithBodyZ) {
  CalibrationRecord active = make_record(swing_result(), {"hmr3300", "sensor-1"});
  active.in_plane_iron = calib::InPlaneIron{};
  active.in_plane_iron->semi_major = 21.0;
  const MonitorCandidate m{.misalignment = {0.045, 0.012},
                           .sigma_alpha_rad = 0.002,
                           .sigma_beta_rad = 0.0015,
                           .samples = 4000,
                           .turning_deg = 4320.0};
  const CalibrationRecord r = record_from_monitor(active, m);
  EXPECT_EQ(r.source, CalibrationSource::mount_monitor);
  EXPECT_EQ(r.misalignment, m.misalignment);
  EXPECT_EQ(r.sigma_beta_rad, 0.0015);
  EXPECT_EQ(r.quality, calib::Quality::good);
  EXPECT_TRUE(r.reasons.empty());
  EXPECT_EQ(r.samples, 4000u);
  EXPECT_EQ(r.coverage_deg, 360.0);
  EXPECT_EQ(r.identity, active.identity);
  ASSERT_TRUE(r.in_plane_iron);
  EXPECT_EQ(r.in_plane_iron->semi_major, 21.0);
  ASSERT_TRUE(r.swing);
  EXPECT_EQ(r.swing->radius_uT, active.swing->radius_uT);
  EXPECT_EQ(r.swing->plane_offset_uT, active.swing->plane_offset_uT);
  // The centre's component along body z moves with body z; its in-plane part stays.
  const Eigen::Vector3d n_old = calib::body_z_in_sensor(active.misalignment);
  const Eigen::Vector3d n_new = calib::body_z_in_sensor(m.misalignment);
  const Eigen::Vector3d& c_old = active.swing->circle_centre_sensor_uT;
  const Eigen::Vector3d& c_new = r.swing->circle_centre_sensor_uT;
  const Eigen::Vector3d in_plane_old = c_old - n_old.dot(c_old) * n_old;
  const Eigen::Vector3d in_plane_new = c_new - n_old.dot(c_old) * n_new;
  EXPECT_LT((in_plane_new - in_plane_old).norm(), 1e-12);
  EXPECT_GT((c_new - c_old).norm(), 1.0) << "a 2.6 degree move of 43.7 uT along body z";
}

TEST(CalibrationRecord, SourceNamesRoundTrip) {
  for (auto s : {CalibrationSource::swing, CalibrationSource::mount_monitor}) {
    EXPECT_EQ(calibration_source_from_string(to_string(s)), s);
  }
  EXPECT_FALSE(calibration_source_from_string("guess"));
}

}  // namespace
}  // namespace cgw::gateway
