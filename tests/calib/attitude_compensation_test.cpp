// Sign conventions of attitude and heading, checked on constructed cases, and the live
// compensation (field, tilt, heading, iron, attitude input).
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "calib/attitude.hpp"
#include "calib/compensation.hpp"
#include "calib/units.hpp"

namespace cgw::calib {
namespace {

// A field with H = 20, V = 45 (inclination about 66 deg, northern hemisphere): north, east, down.
const Eigen::Vector3d kFieldNav(20.0, 0.0, 45.0);

Eigen::Vector3d field_in_body(double heading_deg, double pitch_deg, double roll_deg) {
  return body_from_nav(deg_to_rad(heading_deg), deg_to_rad(pitch_deg), deg_to_rad(roll_deg)) *
         kFieldNav;
}

TEST(Attitude, LevelBodyMeasuresTheConventionsField) {
  for (double psi : {0.0, 30.0, 90.0, 200.0, 315.0}) {
    const Eigen::Vector3d m = field_in_body(psi, 0.0, 0.0);
    const double p = deg_to_rad(psi);
    EXPECT_NEAR(m.x(), 20.0 * std::cos(p), 1e-12);
    EXPECT_NEAR(m.y(), -20.0 * std::sin(p), 1e-12);
    EXPECT_NEAR(m.z(), 45.0, 1e-12);
  }
}

TEST(Attitude, PitchUpAndRollRightHaveTheConventionsSigns) {
  // Nose up: the down direction has a backward (negative x) component.
  EXPECT_LT(down_from_tilt(deg_to_rad(20.0), 0.0).x(), 0.0);
  // Right side down: the down direction has a rightward (positive y) component.
  EXPECT_GT(down_from_tilt(0.0, deg_to_rad(10.0)).y(), 0.0);
  const TiltDeg t = tilt_from_down(down_from_tilt(deg_to_rad(20.0), deg_to_rad(-35.0)));
  EXPECT_NEAR(t.pitch_deg, 20.0, 1e-12);
  EXPECT_NEAR(t.roll_deg, -35.0, 1e-12);
}

TEST(Attitude, PitchUp20AtHeading30GivesHeading30) {
  const Eigen::Vector3d m = field_in_body(30.0, 20.0, 0.0);
  const Eigen::Vector3d down = down_from_tilt(deg_to_rad(20.0), 0.0);
  EXPECT_NEAR(tilt_compensated_heading_deg(m, down), 30.0, 1e-10);
  // Without the tilt compensation the vertical field leaks into x and the heading is wrong.
  EXPECT_GT(std::abs(wrap_180(rad_to_deg(std::atan2(-m.y(), m.x())) - 30.0)), 10.0);
}

TEST(Attitude, TiltCompensationHoldsOnAGridOfAttitudes) {
  for (double psi = 0.0; psi < 360.0; psi += 45.0) {
    for (double theta : {-40.0, -10.0, 0.0, 25.0, 60.0}) {
      for (double phi : {-50.0, 0.0, 15.0, 80.0}) {
        const Eigen::Vector3d m = field_in_body(psi, theta, phi);
        const Eigen::Vector3d d = down_from_tilt(deg_to_rad(theta), deg_to_rad(phi));
        EXPECT_NEAR(wrap_180(tilt_compensated_heading_deg(m, d) - psi), 0.0, 1e-9)
            << psi << " " << theta << " " << phi;
        const AttitudeDeg a = attitude_from_body_from_nav(
            body_from_nav(deg_to_rad(psi), deg_to_rad(theta), deg_to_rad(phi)));
        EXPECT_NEAR(wrap_180(a.heading_deg - psi), 0.0, 1e-9);
        EXPECT_NEAR(a.pitch_deg, theta, 1e-9);
        EXPECT_NEAR(a.roll_deg, phi, 1e-9);
      }
    }
  }
}

// body_from_nav is written out in closed form for speed; it must equal the product of the
// three elementary passive rotations R1(roll) R2(pitch) R3(heading) of docs/conventions.md.
TEST(Attitude, ClosedFormEqualsTheProductOfElementaryRotations) {
  const auto r2 = [](double t) {
    Eigen::Matrix3d r;
    r << std::cos(t), 0.0, -std::sin(t), 0.0, 1.0, 0.0, std::sin(t), 0.0, std::cos(t);
    return r;
  };
  const auto r3 = [](double t) {
    Eigen::Matrix3d r;
    r << std::cos(t), std::sin(t), 0.0, -std::sin(t), std::cos(t), 0.0, 0.0, 0.0, 1.0;
    return r;
  };
  for (double psi : {0.0, 29.5, 90.0, 181.0, 359.99}) {
    for (double theta : {-89.0, -20.0, 0.0, 7.5, 60.0}) {
      for (double phi : {-179.0, -45.0, 0.0, 12.0, 180.0}) {
        const double h = deg_to_rad(psi), p = deg_to_rad(theta), r = deg_to_rad(phi);
        const Eigen::Matrix3d product = rotation_x(r) * r2(p) * r3(h);
        EXPECT_LT((body_from_nav(h, p, r) - product).cwiseAbs().maxCoeff(), 1e-15)
            << psi << " " << theta << " " << phi;
      }
    }
  }
}

TEST(Attitude, TrueHeadingAddsEastDeclinationAndWraps) {
  EXPECT_NEAR(true_heading_deg(350.0, 15.0), 5.0, 1e-12);
  EXPECT_NEAR(true_heading_deg(10.0, -15.0), 355.0, 1e-12);
  EXPECT_EQ(wrap_360(360.0), 0.0);
  EXPECT_EQ(wrap_360(-720.0), 0.0);
  EXPECT_NEAR(wrap_180(190.0), -170.0, 1e-12);
}

// A compass mounted with misalignment m on a carrier at attitude (psi, theta, phi): what it
// reports about itself.
struct SensorView {
  AttitudeDeg attitude;
  Eigen::Vector3d field;
  Eigen::Vector3d accel;
};

SensorView sensor_view(const Misalignment& m, double psi, double theta, double phi) {
  const Eigen::Matrix3d cbn = body_from_nav(deg_to_rad(psi), deg_to_rad(theta), deg_to_rad(phi));
  const Eigen::Matrix3d csn = sensor_from_body(m) * cbn;
  return {attitude_from_body_from_nav(csn), csn * kFieldNav, csn * Eigen::Vector3d(0.0, 0.0, -1.0)};
}

TEST(Attitude, CarrierAttitudeFromSensorAttitudeUndoesTheMounting) {
  const Misalignment m{deg_to_rad(4.0), deg_to_rad(-7.0)};
  for (double psi : {0.0, 123.0, 271.0}) {
    for (double theta : {-15.0, 0.0, 30.0}) {
      for (double phi : {-20.0, 0.0, 45.0}) {
        const SensorView v = sensor_view(m, psi, theta, phi);
        const AttitudeDeg c = carrier_attitude_from_sensor(m, v.attitude);
        EXPECT_NEAR(wrap_180(c.heading_deg - psi), 0.0, 1e-9);
        EXPECT_NEAR(c.pitch_deg, theta, 1e-9);
        EXPECT_NEAR(c.roll_deg, phi, 1e-9);
        const TiltDeg t = carrier_tilt_from_sensor(m, {v.attitude.pitch_deg, v.attitude.roll_deg});
        EXPECT_NEAR(t.pitch_deg, theta, 1e-9);
        EXPECT_NEAR(t.roll_deg, phi, 1e-9);
      }
    }
  }
  // A level carrier: the sensor reports pitch -alpha and roll beta.
  const SensorView level = sensor_view(m, 0.0, 0.0, 0.0);
  EXPECT_NEAR(level.attitude.pitch_deg, -4.0, 1e-9);
  EXPECT_NEAR(level.attitude.roll_deg, -7.0, 1e-9);
}

TEST(Compensation, FieldAndHeadingFromPitchRollOrAccelerometer) {
  const CommittedCalibration cal{{deg_to_rad(4.0), deg_to_rad(-7.0)}, std::nullopt, false};
  const Compensator comp(cal);
  const SensorView v = sensor_view(cal.misalignment, 30.0, 20.0, -12.0);
  const Eigen::Vector3d truth = field_in_body(30.0, 20.0, -12.0);

  SensorTilt from_angles;
  from_angles.pitch_sensor_deg = v.attitude.pitch_deg;
  from_angles.roll_sensor_deg = v.attitude.roll_deg;
  SensorTilt from_accel;
  from_accel.accel_sensor = v.accel * 9.81;  // any unit
  for (const SensorTilt& tilt : {from_angles, from_accel}) {
    const CarrierField out = comp.compensate(v.field, tilt);
    EXPECT_LT((out.field_body - truth).norm(), 1e-10);
    EXPECT_TRUE(out.tilt_compensated);
    EXPECT_NEAR(out.heading_magnetic_deg, 30.0, 1e-9);
    ASSERT_TRUE(out.carrier_tilt);
    EXPECT_NEAR(out.carrier_tilt->pitch_deg, 20.0, 1e-9);
    EXPECT_NEAR(out.carrier_tilt->roll_deg, -12.0, 1e-9);
  }
  // The same through the convenience function, and the attitude-input path.
  EXPECT_NEAR(compensate_field(cal, v.field, from_angles).heading_magnetic_deg, 30.0, 1e-9);
  const AttitudeDeg a = comp.carrier_attitude(v.attitude);
  EXPECT_NEAR(a.heading_deg, 30.0, 1e-9);
  EXPECT_NEAR(a.pitch_deg, 20.0, 1e-9);
}

TEST(Compensation, WithoutTiltTheCarrierIsAssumedLevel) {
  const CommittedCalibration cal{{deg_to_rad(2.0), deg_to_rad(3.0)}, std::nullopt, false};
  const SensorView v = sensor_view(cal.misalignment, 250.0, 0.0, 0.0);
  const CarrierField out = Compensator(cal).compensate(v.field);
  EXPECT_FALSE(out.tilt_compensated);
  EXPECT_FALSE(out.carrier_tilt.has_value());
  EXPECT_NEAR(out.heading_magnetic_deg, 250.0, 1e-9);
  // Uncompensated, the 2-3 degree tilt of the sensor with a steep field costs degrees.
  const double raw = wrap_360(rad_to_deg(std::atan2(-v.field.y(), v.field.x())));
  EXPECT_GT(std::abs(wrap_180(raw - 250.0)), 2.0);
}

TEST(Compensation, SmallAngleEq2IsCloseAtArcMinutesAndWrongAtDegrees) {
  // At the paper's +-20 arc-minutes Eq. 2 agrees with the exact inverse to second order; at
  // 5/10 degrees it is visibly off (conventions.md). The exact path is the default.
  for (const auto& [m, lo, hi] :
       {std::tuple{Misalignment{deg_to_rad(0.33), deg_to_rad(-0.33)}, 0.0, 0.002},
        std::tuple{Misalignment{deg_to_rad(5.0), deg_to_rad(10.0)}, 0.3, 1.0}}) {
    CommittedCalibration cal{m, std::nullopt, false};
    const SensorView v = sensor_view(m, 30.0, 20.0, -12.0);
    SensorTilt tilt;
    tilt.pitch_sensor_deg = v.attitude.pitch_deg;
    tilt.roll_sensor_deg = v.attitude.roll_deg;
    EXPECT_NEAR(Compensator(cal).compensate(v.field, tilt).heading_magnetic_deg, 30.0, 1e-9);
    cal.small_angle = true;
    const double err =
        std::abs(wrap_180(Compensator(cal).compensate(v.field, tilt).heading_magnetic_deg - 30.0));
    EXPECT_GE(err, lo);
    EXPECT_LT(err, hi);
  }
}

TEST(Compensation, InPlaneIronOnlyWhenEnabled) {
  InPlaneIron iron;
  iron.hard_iron_body_xy = Eigen::Vector2d(5.0, -3.0);
  iron.soft_iron_correction << 1.1, 0.0, 0.0, 0.9;
  CommittedCalibration cal{{}, iron, false};
  const Eigen::Vector3d m(25.0, -5.0, 40.0);
  EXPECT_LT((Compensator(cal).compensate(m).field_body - m).norm(), 1e-15);
  cal.iron_correction_enabled = true;
  const Eigen::Vector3d out = Compensator(cal).compensate(m).field_body;
  EXPECT_NEAR(out.x(), 1.1 * 20.0, 1e-12);
  EXPECT_NEAR(out.y(), 0.9 * -2.0, 1e-12);
  EXPECT_EQ(out.z(), 40.0);
  // Enabled but nothing committed: nothing applied.
  const CommittedCalibration none{{}, std::nullopt, true};
  EXPECT_LT((Compensator(none).compensate(m).field_body - m).norm(), 1e-15);
}

}  // namespace
}  // namespace cgw::calib
