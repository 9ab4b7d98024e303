// The tilt a compass sample says its SENSOR frame had at the field reading, as the compensation
// and the integrity monitors take it: pitch and roll only when both are there and neither is
// flagged by the device, the accelerometer whenever it is finite. Degrees, g.
#pragma once

#include "calib/compensation.hpp"
#include "gateway/serial/compass_sample.hpp"

namespace cgw::gateway {

calib::SensorTilt sample_tilt(const serial::CompassSample& s) noexcept;

// The sample's sensor-frame field when it can be used: present, finite, no axis saturated.
const Eigen::Vector3d* usable_field(const serial::CompassSample& s) noexcept;

}  // namespace cgw::gateway
