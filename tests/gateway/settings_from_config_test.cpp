#include "gateway/config/settings_from_config.hpp"

#include <chrono>

#include <gtest/gtest.h>

namespace cgw::gateway {
namespace {

using namespace std::chrono_literals;

TEST(SettingsFromConfig, IdentityIsProtocolAndDeviceUnlessASensorIdIsSet) {
  GatewayConfig c;
  c.serial.protocol = SerialProtocol::os5000;
  c.serial.device = "/dev/serial/by-id/usb-FTDI_A1";
  EXPECT_EQ(sensor_identity(c), (SensorIdentity{"os5000", "/dev/serial/by-id/usb-FTDI_A1"}));
  c.serial.sensor_id = "compass-17";
  EXPECT_EQ(sensor_identity(c), (SensorIdentity{"os5000", "compass-17"}));
}

TEST(SettingsFromConfig, SessionSettingsFollowTheConfiguration) {
  GatewayConfig c;
  c.calibration.timeout = 90s;
  c.calibration.target_coverage_deg = 300.0;
  c.calibration.min_samples = 40;
  c.calibration.max_angle_deg = 12.0;
  c.calibration.method = calib::Method::paper;
  c.calibration.access_key = 7;
  c.rates.calibration_status_active_hz = 4.0;
  c.rates.calibration_status_idle_hz = 0.1;
  c.output.declination_deg = 3.5;
  const SessionSettings s = session_settings(c);
  EXPECT_EQ(s.default_timeout, 90s);
  EXPECT_EQ(s.target_coverage_deg, 300.0);
  EXPECT_EQ(s.min_samples, 40u);
  EXPECT_EQ(s.estimator.max_angle_deg, 12.0);
  EXPECT_EQ(s.estimator.method, calib::Method::paper);
  EXPECT_EQ(s.access_key, 7);
  EXPECT_EQ(s.status_period_active, 250ms);
  EXPECT_EQ(s.status_period_idle, 10s);
  EXPECT_EQ(s.declination_deg, 3.5);
  EXPECT_EQ(s.identity, sensor_identity(c));
}

TEST(SettingsFromConfig, ModeSwitchOnlyForAnHmr3300AndOnlyWhenAllowed) {
  GatewayConfig c;
  c.serial.protocol = SerialProtocol::hmr3300;
  c.calibration.allow_sensor_mode_switch = true;
  EXPECT_TRUE(session_settings(c).sensor_mode_switch_allowed);
  c.calibration.allow_sensor_mode_switch = false;
  EXPECT_FALSE(session_settings(c).sensor_mode_switch_allowed);
  c.calibration.allow_sensor_mode_switch = true;
  c.serial.protocol = SerialProtocol::hmr3000;  // no mode to switch
  EXPECT_FALSE(session_settings(c).sensor_mode_switch_allowed);
}

}  // namespace
}  // namespace cgw::gateway
