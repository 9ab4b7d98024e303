// The carrier's motion for compass-sim, from a small script such as
//     "hold 30 2; rotate 360 36; hold 0 5"
// hold H D     turn to H degrees at once and stay there for D seconds
// rotate A D   turn by A degrees (signed, clockwise positive) at a constant rate over D seconds
// wait D       stay for D seconds
// tilt P R     tilt the rotation plane to pitch P, roll R degrees at once (stays)
// The carrier turns about its own z axis inside the rotation plane, like a board on a tilted
// turntable (the seed paper's "calibration in any plane"); with a level plane the rotation angle
// is the heading. After the last command the carrier keeps its final pose. Times in seconds of
// simulated time.
#pragma once

#include <string_view>
#include <vector>

namespace cgw::sim {

struct CarrierPose {
  double rotation_deg = 0.0;  // about the plane normal; the heading when the plane is level
  double plane_pitch_deg = 0.0;
  double plane_roll_deg = 0.0;
};

class MotionScript {
 public:
  // Throws std::invalid_argument naming the bad command.
  static MotionScript parse(std::string_view text, CarrierPose initial = {});

  CarrierPose at(double t_s) const noexcept;
  double duration_s() const noexcept { return pieces_.empty() ? 0.0 : pieces_.back().t1; }

 private:
  struct Piece {
    double t0, t1;
    CarrierPose start;
    double rate_deg_per_s;
  };
  std::vector<Piece> pieces_;
  CarrierPose final_;
};

}  // namespace cgw::sim
