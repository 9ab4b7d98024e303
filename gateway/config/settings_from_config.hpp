// The parts of the configuration that the calibration session and the store need, derived in
// one place so that the daemon and the tests build them the same way.
#pragma once

#include "gateway/calibration/calibration_record.hpp"
#include "gateway/calibration/calibration_session.hpp"
#include "gateway/config/gateway_config.hpp"

namespace cgw::gateway {

// Protocol name ("hmr3300", ...) and serial.sensor_id, or the serial device path when empty.
SensorIdentity sensor_identity(const GatewayConfig& config);

// Timeouts, thresholds, access key, estimator options, status periods (from the rates) and the
// mode-switch permission (an HMR3300 with calibration.allow_sensor_mode_switch).
SessionSettings session_settings(const GatewayConfig& config);

}  // namespace cgw::gateway
