#include "gateway/config/settings_from_config.hpp"

#include <chrono>
#include <string>

#include "gateway/config/config_names.hpp"

namespace cgw::gateway {
namespace {

SessionClock::duration period_of(double hz) {
  return std::chrono::duration_cast<SessionClock::duration>(
      std::chrono::duration<double>(1.0 / hz));
}

}  // namespace

SensorIdentity sensor_identity(const GatewayConfig& config) {
  return {std::string(name_of(config.serial.protocol)),
          config.serial.sensor_id.empty() ? config.serial.device : config.serial.sensor_id};
}

SessionSettings session_settings(const GatewayConfig& config) {
  SessionSettings s;
  s.identity = sensor_identity(config);
  s.default_timeout = config.calibration.timeout;
  s.target_coverage_deg = config.calibration.target_coverage_deg;
  s.min_samples = config.calibration.min_samples;
  s.max_samples = kMaxSessionSamples;
  s.access_key = config.calibration.access_key;
  s.sensor_mode_switch_allowed = config.serial.protocol == SerialProtocol::hmr3300 &&
                                 config.calibration.allow_sensor_mode_switch;
  s.estimator.method = config.calibration.method;
  s.estimator.max_angle_deg = config.calibration.max_angle_deg;
  s.estimator.fit_in_plane_iron = true;  // stored with the calibration; applied per config
  s.status_period_active = period_of(config.rates.calibration_status_active_hz);
  s.status_period_idle = period_of(config.rates.calibration_status_idle_hz);
  s.declination_deg = config.output.declination_deg.value_or(0.0);
  return s;
}

}  // namespace cgw::gateway
