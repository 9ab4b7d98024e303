// Plausibility limits applied at the input boundary, in our units (degrees, microtesla, g). A
// value outside them is a corrupted line, not a measurement: the parsers reject it with
// RejectReason::out_of_range. Generous on purpose: they catch garbage, not unusual installations.
// The field magnitude is the exception: beyond kFieldMagnitudeLimit_uT the field (only) is
// dropped and flagged, because its usual cause is a wrong scale, not a corrupt line.
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "gateway/serial/compass_sample.hpp"

namespace cgw::serial {

inline constexpr double kHeadingMaxDeg = 360.0;  // [0, 360]; 360 is folded to 0
inline constexpr double kPitchLimitDeg = 90.0;   // |pitch| <= 90
inline constexpr double kRollLimitDeg = 180.0;   // |roll| <= 180
// 10 mT (100 gauss) per axis: far beyond any compass's range, Earth's field is < 70 uT.
inline constexpr double kFieldComponentLimit_uT = 10000.0;
// 1 mT (10 gauss) for the magnitude: above the range of compass magnetometers (the widest common
// ones end near 8 gauss, 800 uT), 15 times Earth's strongest field (about 67 uT). A larger
// magnitude comes from a wrong scale (an OS5000 whose user never entered the local field sends
// arbitrary units: its manual's example line is 13 400 uT read as milligauss) or a corrupt line;
// used as a field it would put garbage into the heading and the calibration.
inline constexpr double kFieldMagnitudeLimit_uT = 1000.0;
inline constexpr double kAccelComponentLimit_g = 16.0;
inline constexpr double kTemperatureMinDegC = -60.0;
inline constexpr double kTemperatureMaxDegC = 150.0;
// The HMR3x00's 16-bit ADC: a magnetometer count outside this is not one.
inline constexpr long long kHmr3300CountLimit = 32767;

// Absolute limit of the parsers on one line; the framer's configurable cap is at most this.
inline constexpr std::size_t kMaxLineLength = 512;

// Stores `field_uT` in the sample when its magnitude is physically possible; otherwise leaves the
// field empty and sets DeviceStatus::field_implausible (the rest of the line stays usable).
inline void set_field_if_plausible(CompassSample& s, const Eigen::Vector3d& field_uT) noexcept {
  if (field_uT.norm() <= kFieldMagnitudeLimit_uT) {
    s.field_sensor_uT = field_uT;
  } else {
    s.status = s.status | DeviceStatus::field_implausible;
  }
}

// A sample left with nothing but the implausible-field flag is a line without a usable value.
inline bool only_an_implausible_field(const CompassSample& s) noexcept {
  return !has_measurement(s) && s.status == DeviceStatus::field_implausible;
}

}  // namespace cgw::serial
