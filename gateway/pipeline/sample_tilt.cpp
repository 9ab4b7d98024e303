#include "gateway/pipeline/sample_tilt.hpp"

namespace cgw::gateway {
namespace {

bool finite(const Eigen::Vector3d& v) noexcept {
  return v.allFinite();
}

}  // namespace

calib::SensorTilt sample_tilt(const serial::CompassSample& s) noexcept {
  using serial::DeviceStatus;
  calib::SensorTilt tilt;
  const bool pitch_ok = s.pitch_sensor_deg && !has(s.status, DeviceStatus::pitch_alarm);
  const bool roll_ok = s.roll_sensor_deg && !has(s.status, DeviceStatus::roll_alarm);
  if (pitch_ok && roll_ok) {
    tilt.pitch_sensor_deg = s.pitch_sensor_deg;
    tilt.roll_sensor_deg = s.roll_sensor_deg;
  }
  if (s.accel_sensor_g && finite(*s.accel_sensor_g)) tilt.accel_sensor = s.accel_sensor_g;
  return tilt;
}

const Eigen::Vector3d* usable_field(const serial::CompassSample& s) noexcept {
  if (!s.field_sensor_uT || !finite(*s.field_sensor_uT) ||
      has(s.status, serial::DeviceStatus::field_saturated)) {
    return nullptr;
  }
  return &*s.field_sensor_uT;
}

}  // namespace cgw::gateway
