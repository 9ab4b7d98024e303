// The carrier's motion for compass-sim, from a small script such as
//     "hold 30 2; rotate 360 36; hold 0 5"
// hold H D     turn to H degrees at once and stay there for D seconds
// rotate A D   turn by A degrees (signed, clockwise positive) at a constant rate over D seconds
// wait D       stay for D seconds
// tilt P R     tilt the rotation plane to pitch P, roll R degrees at once (stays)
// drive M [S]  M (at most 1440) minutes of ordinary road driving, random with seed S (default 1): straight
//              legs of 10-60 s and turns of 20-180 degrees either way at 5-25 deg/s, each on a
//              road of its own grade (pitch, sigma 2 deg, within +-6) and banking (roll, sigma
//              1.5 deg, within +-4), with engine/road vibration (a few tenths of a degree of
//              pitch/roll jitter, deterministic in time). The plane's tilt before the drive is
//              restored after it.
// remount A B  the compass's tilt misalignment becomes alpha A, beta B degrees at this moment
//              (a bracket bent, the sensor knocked): the simulator measures with it from now on
// disturb U D [AZ DIP]  an added field of U microtesla for D seconds from this moment (a truck,
//              a bridge), in a fixed navigation-frame direction: azimuth AZ clockwise from
//              north, dip DIP below the horizontal (default 90 and 60: east and mostly down, so
//              it moves the magnitude, the inclination and the heading). Takes no time itself.
// The carrier turns about its own z axis inside the rotation plane, like a board on a tilted
// turntable (the seed paper's "calibration in any plane"); with a level plane the rotation angle
// is the heading. After the last command the carrier keeps its final pose. Times in seconds of
// simulated time.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace cgw::sim {

struct CarrierPose {
  double rotation_deg = 0.0;  // about the plane normal; the heading when the plane is level
  double plane_pitch_deg = 0.0;
  double plane_roll_deg = 0.0;
};

// `remount`: from t_s on, the mounting's tilt misalignment is (alpha_deg, beta_deg).
struct MountChange {
  double t_s = 0.0;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
};

// `disturb`: an added field over [t0_s, t1_s).
struct FieldDisturbance {
  double t0_s = 0.0;
  double t1_s = 0.0;
  double strength_uT = 0.0;
  double azimuth_deg = 90.0;  // clockwise from north
  double dip_deg = 60.0;      // below the horizontal

  // The added field in the navigation frame (north, east, down), microtesla.
  Eigen::Vector3d field_nav_uT() const noexcept;
};

class MotionScript {
 public:
  // Throws std::invalid_argument naming the bad command.
  static MotionScript parse(std::string_view text, CarrierPose initial = {});

  CarrierPose at(double t_s) const noexcept;
  double duration_s() const noexcept { return pieces_.empty() ? 0.0 : pieces_.back().t1; }

  // The latest remount at or before t_s, nullptr before the first (the configured mounting).
  const MountChange* mount_at(double t_s) const noexcept;
  // The sum of the disturbances active at t_s, navigation frame, microtesla.
  Eigen::Vector3d disturbance_nav_uT(double t_s) const noexcept;
  const std::vector<MountChange>& mount_changes() const noexcept { return mounts_; }
  const std::vector<FieldDisturbance>& disturbances() const noexcept { return disturbances_; }

 private:
  struct Piece {
    double t0, t1;
    CarrierPose start;
    double rate_deg_per_s;
    bool vibration = false;  // a drive's piece: add the vibration jitter
  };
  // Appends `drive minutes seed` from time t and pose; returns the end time.
  double add_drive(double t, CarrierPose& pose, double minutes, std::uint64_t seed);
  CarrierPose vibrate(CarrierPose pose, double t_s) const noexcept;

  std::vector<Piece> pieces_;
  std::vector<MountChange> mounts_;
  std::vector<FieldDisturbance> disturbances_;
  // Vibration: three sines per axis (pitch, roll, yaw) with phases drawn from the drive's seed.
  std::vector<double> vibration_phase_;
  CarrierPose final_;
};

}  // namespace cgw::sim
