// Plausibility limits applied at the input boundary, in our units (degrees, microtesla, g). A
// value outside them is a corrupted line, not a measurement: the parsers reject it with
// RejectReason::out_of_range. Generous on purpose: they catch garbage, not unusual installations.
#pragma once

#include <cstddef>

namespace cgw::serial {

inline constexpr double kHeadingMaxDeg = 360.0;  // [0, 360]; 360 is folded to 0
inline constexpr double kPitchLimitDeg = 90.0;   // |pitch| <= 90
inline constexpr double kRollLimitDeg = 180.0;   // |roll| <= 180
// 10 mT (100 gauss) per axis: far beyond any compass's range, Earth's field is < 70 uT.
inline constexpr double kFieldComponentLimit_uT = 10000.0;
inline constexpr double kAccelComponentLimit_g = 16.0;
inline constexpr double kTemperatureMinDegC = -60.0;
inline constexpr double kTemperatureMaxDegC = 150.0;
// The HMR3x00's 16-bit ADC: a magnetometer count outside this is not one.
inline constexpr long long kHmr3300CountLimit = 32767;

// Absolute limit of the parsers on one line; the framer's configurable cap is at most this.
inline constexpr std::size_t kMaxLineLength = 512;

}  // namespace cgw::serial
