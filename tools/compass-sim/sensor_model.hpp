// The physics of compass-sim, in the convention of docs/conventions.md.
//
// Frames: navigation n = (true north, east, down); body b of the carrier (x forward, y right,
// z down); sensor s of the compass. The carrier's attitude is C_bn = R3(rot) R1(plane roll)
// R2(plane pitch) (standard passive rotations: a board turned by `rot` about its own z axis on
// a plane tilted by pitch then roll), so a level plane gives the usual 3-2-1 heading.
//
//   field, nav frame     m_n = (H cos D, H sin D, V)          (D: declination, east positive)
//   body frame           m_b = C_bn m_n
//   sensor frame         m_s = M(alpha, beta) R3(yaw offset) m_b   M = Rx(beta) Ry(alpha) of
//                                                                 calib/misalignment.hpp
//   (a disturbance d_n adds to m_n before the rotations: it is a field like the earth's)
//   what it measures     S m_s + h (soft iron S, hard iron h, sensor frame) + white noise
//   accelerometer        f_s = M R3(yaw) C_bn (0, 0, -1) g (specific force at rest)
//
// The device's own pitch/roll come from f_s (plus angle noise) and its heading from levelling
// its measured field with them: a misaligned compass reports the attitude of its own frame,
// and hard/soft iron disturb its heading as they would on a real, uncalibrated one. Units:
// microtesla, degrees, g.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "calib/misalignment.hpp"
#include "tools/compass-sim/motion_script.hpp"

namespace cgw::sim {

struct EarthField {
  double horizontal_uT = 25.0;
  double vertical_uT = 43.3;  // down positive (northern hemisphere)
  double declination_deg = 0.0;
};

struct Mounting {
  calib::Misalignment tilt;     // radians
  double yaw_offset_rad = 0.0;  // not observable from a swing (docs/conventions.md)
};

struct SensorErrors {
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();
  double field_noise_uT = 0.0;   // 1 sigma per axis
  double angle_noise_deg = 0.0;  // 1 sigma on the device's pitch and roll
};

// Noise-free truth at one instant.
struct TruthState {
  double heading_true_deg = 0.0;  // carrier 3-2-1 Euler angles
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  Eigen::Vector3d field_body_uT = Eigen::Vector3d::Zero();
  Eigen::Vector3d field_sensor_uT = Eigen::Vector3d::Zero();  // S m_s + h, no noise
  Eigen::Vector3d accel_sensor_g = Eigen::Vector3d::Zero();
  // The mounting in force and the added (disturbing) field's strength, for the truth CSV.
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double disturbance_uT = 0.0;
};

// What the device computes, before quantisation.
struct DeviceReading {
  Eigen::Vector3d field_sensor_uT = Eigen::Vector3d::Zero();  // with noise
  double heading_magnetic_deg = 0.0;                          // [0, 360)
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  Eigen::Vector3d accel_sensor_g = Eigen::Vector3d::Zero();  // consistent with pitch/roll
};

class SensorModel {
 public:
  SensorModel(EarthField field, Mounting mounting, SensorErrors errors, std::uint64_t seed);

  // `disturbance_nav_uT`: a field added to the earth's (navigation frame), e.g. a passing truck.
  TruthState truth(const CarrierPose& pose,
                   const Eigen::Vector3d& disturbance_nav_uT = Eigen::Vector3d::Zero()) const;
  DeviceReading read(const TruthState& truth);  // draws noise: deterministic for a seed

  const EarthField& field() const noexcept { return field_; }
  // A remount: the tilt misalignment changes, the yaw offset stays.
  void set_tilt_misalignment(const calib::Misalignment& tilt) noexcept;
  const Mounting& mounting() const noexcept { return mounting_; }

 private:
  EarthField field_;
  Mounting mounting_;
  SensorErrors errors_;
  Eigen::Matrix3d sensor_from_body_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
};

// Standard passive rotations (aerospace 3-2-1 building blocks), radians.
Eigen::Matrix3d r1(double rad);
Eigen::Matrix3d r2(double rad);
Eigen::Matrix3d r3(double rad);

// Heading (clockwise from the field's north) of a frame whose measured field is `field` and whose
// pitch/roll are given: level the field, then atan2(-y, x). Degrees in [0, 360).
double levelled_heading_deg(const Eigen::Vector3d& field, double pitch_deg, double roll_deg);

}  // namespace cgw::sim
