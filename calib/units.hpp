// Degree/radian conversion. Radians inside the math, degrees at the user-facing edges
// (docs/conventions.md, "Units on the bus").
#pragma once

#include <numbers>

namespace cgw::calib {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

constexpr double deg_to_rad(double deg) noexcept {
  return deg * kRadPerDeg;
}
constexpr double rad_to_deg(double rad) noexcept {
  return rad * kDegPerRad;
}

}  // namespace cgw::calib
