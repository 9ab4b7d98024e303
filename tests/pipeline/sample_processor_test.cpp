#include "gateway/pipeline/sample_processor.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "calib/attitude.hpp"
#include "calib/misalignment.hpp"

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace sample_processor_test {
namespace {

using cgw::calib::CommittedCalibration;
using cgw::calib::Misalignment;
using cgw::gateway::CompensationMethod;
using cgw::gateway::HeadingSettings;
using cgw::gateway::SampleProcessor;
using cgw::serial::CompassSample;
using cgw::serial::DeviceStatus;

constexpr double kDeg = std::numbers::pi / 180.0;
const Misalignment kMount{4.0 * kDeg, -7.0 * kDeg};

// A level carrier at heading psi in H = 20, V = 45 uT: m_b = (H cos psi, -H sin psi, V).
Eigen::Vector3d body_field(double psi_deg) {
  return {20.0 * std::cos(psi_deg * kDeg), -20.0 * std::sin(psi_deg * kDeg), 45.0};
}

CompassSample field_sample(double psi_deg) {
  CompassSample s;
  s.field_sensor_uT = cgw::calib::to_sensor_frame(kMount, body_field(psi_deg));
  return s;
}

SampleProcessor calibrated(HeadingSettings h = {}) {
  SampleProcessor p(h);
  p.set_calibration(CommittedCalibration{kMount, std::nullopt, false}, CompensationMethod::exact);
  return p;
}

TEST(SampleProcessor, UncalibratedPassesTheSensorFieldThrough) {
  SampleProcessor p({});
  const auto out = p.process(field_sample(30.0));
  EXPECT_FALSE(out.compensated);
  ASSERT_TRUE(out.field_body_uT && out.field_sensor_uT);
  EXPECT_LT((*out.field_body_uT - *out.field_sensor_uT).norm(), 1e-12);
  // The misalignment shows: X off by ~ V sin(alpha).
  EXPECT_GT(std::abs(out.field_body_uT->x() - body_field(30.0).x()), 2.0);
}

TEST(SampleProcessor, CalibratedRemovesTheMisalignmentExactly) {
  const auto p = calibrated();
  for (double psi : {0.0, 45.0, 123.0, 271.0}) {
    const auto out = p.process(field_sample(psi));
    EXPECT_TRUE(out.compensated);
    ASSERT_TRUE(out.field_body_uT);
    EXPECT_LT((*out.field_body_uT - body_field(psi)).norm(), 1e-9) << psi;
    ASSERT_TRUE(out.heading_deg);
    EXPECT_NEAR(cgw::calib::wrap_180(*out.heading_deg - psi), 0.0, 1e-9) << psi;
    EXPECT_TRUE(out.level_assumed) << "no tilt in the sample: level assumed, and flagged";
    EXPECT_FALSE(out.pitch_deg);
  }
}

TEST(SampleProcessor, SmallAngleModelIsOfferedAndVisiblyWorseAtLargeAngles) {
  SampleProcessor p({});
  p.set_calibration(CommittedCalibration{kMount, std::nullopt, false},
                    CompensationMethod::small_angle);
  const auto out = p.process(field_sample(60.0));
  ASSERT_TRUE(out.field_body_uT);
  const double err = (*out.field_body_uT - body_field(60.0)).norm();
  EXPECT_GT(err, 0.05);  // 4 and 7 degrees are far outside the paper's +-20 arc-minutes
  EXPECT_LT(err, 2.0);
}

TEST(SampleProcessor, TrueHeadingAddsTheDeclinationEastPositive) {
  auto p = calibrated({cgw::can::HeadingReference::true_north, 5.5});
  const auto out = p.process(field_sample(357.0));
  ASSERT_TRUE(out.heading_deg);
  EXPECT_NEAR(*out.heading_deg, 2.5, 1e-9);  // 357 + 5.5 wraps to 2.5
  EXPECT_EQ(out.reference, cgw::can::HeadingReference::true_north);
  p.set_declination(-10.0);
  EXPECT_NEAR(*p.process(field_sample(5.0)).heading_deg, 355.0, 1e-9);
}

TEST(SampleProcessor, TiltInTheSampleGivesATiltCompensatedHeading) {
  const auto p = calibrated();
  // The carrier pitched up 20 deg at heading 30: what the misaligned sensor reports.
  const double psi = 30.0, theta = 20.0;
  const Eigen::Matrix3d c_bn = cgw::calib::body_from_nav(psi * kDeg, theta * kDeg, 0.0);
  const Eigen::Vector3d nav(20.0, 0.0, 45.0);  // north, east, down
  CompassSample s;
  s.field_sensor_uT = cgw::calib::to_sensor_frame(kMount, c_bn * nav);
  const auto sensor_tilt = cgw::calib::tilt_from_down(
      cgw::calib::to_sensor_frame(kMount, cgw::calib::down_from_tilt(theta * kDeg, 0.0)));
  s.pitch_sensor_deg = sensor_tilt.pitch_deg;
  s.roll_sensor_deg = sensor_tilt.roll_deg;
  const auto out = p.process(s);
  ASSERT_TRUE(out.heading_deg && out.pitch_deg && out.roll_deg);
  EXPECT_FALSE(out.level_assumed);
  EXPECT_NEAR(*out.heading_deg, psi, 1e-6);
  EXPECT_NEAR(*out.pitch_deg, theta, 1e-6);
  EXPECT_NEAR(*out.roll_deg, 0.0, 1e-6);
}

TEST(SampleProcessor, AttitudeInputIsComposedWithTheMisalignment) {
  const auto p = calibrated();
  // A level carrier: the misaligned sensor sees itself pitched/rolled by the mounting.
  const auto sensor_tilt = cgw::calib::tilt_from_down(
      cgw::calib::to_sensor_frame(kMount, Eigen::Vector3d(0.0, 0.0, 1.0)));
  CompassSample s;
  s.heading_sensor_deg = 80.0;
  s.pitch_sensor_deg = sensor_tilt.pitch_deg;
  s.roll_sensor_deg = sensor_tilt.roll_deg;
  const auto out = p.process(s);
  ASSERT_TRUE(out.pitch_deg && out.roll_deg && out.heading_deg);
  EXPECT_NEAR(*out.pitch_deg, 0.0, 1e-6);
  EXPECT_NEAR(*out.roll_deg, 0.0, 1e-6);
  EXPECT_FALSE(out.field_body_uT);
}

TEST(SampleProcessor, DeviceAlarmsMakeTheirValuesNotAvailable) {
  const auto p = calibrated();
  CompassSample s;
  s.heading_sensor_deg = 10.0;
  s.pitch_sensor_deg = 1.0;
  s.roll_sensor_deg = 2.0;
  s.status = DeviceStatus::heading_alarm;
  auto out = p.process(s);
  EXPECT_FALSE(out.heading_deg);
  EXPECT_TRUE(out.device_alarm);
  EXPECT_TRUE(out.pitch_deg);  // tilt still usable
  CompassSample f = field_sample(10.0);
  f.status = DeviceStatus::field_saturated;
  out = p.process(f);
  EXPECT_FALSE(out.field_body_uT);
  EXPECT_FALSE(out.field_sensor_uT);
}

}  // namespace

}  // namespace sample_processor_test
