// compass-ctl's GatewayView: frames of the node folded in, others ignored, rates, and the health
// verdict behind `compass-ctl status`'s exit status.
#include "tools/compass-ctl/gateway_view.hpp"

#include <gtest/gtest.h>

namespace cgw::ctl {
namespace {

TEST(GatewayView, FoldsInTheNodesMessagesAndIgnoresOtherNodes) {
  const auto ids = can::default_scheme(false, 2);
  GatewayView v;
  can::CompassHeadingMsg h;
  h.heading_deg = 123.45;
  h.sensor_state = can::SensorState::ok;
  EXPECT_FALSE(v.apply(can::encode(h, can::default_scheme(false, 3)), ids, 1.0));
  EXPECT_FALSE(v.heading);
  EXPECT_EQ(v.apply(can::encode(h, ids), ids, 1.5), can::MessageKind::compass_heading);
  ASSERT_TRUE(v.heading);
  EXPECT_NEAR(*v.heading->heading_deg, 123.45, 0.005);
  EXPECT_EQ(v.first_seen_s, 1.5);
  EXPECT_EQ(v.of(can::MessageKind::compass_heading).count, 1u);
}

TEST(GatewayView, RateIsFramesPerSecondOverTheWindow) {
  const auto ids = can::default_scheme(false, 0);
  GatewayView v;
  for (int i = 0; i <= 30; ++i) {
    v.apply(can::encode(can::CompassFieldMsg{1.0, 2.0, 3.0, 0}, ids), ids, 0.1 * i);
  }
  EXPECT_NEAR(v.of(can::MessageKind::compass_field).rate_hz(3.0), 10.0, 0.01);
  // Nothing new for longer than the window: no rate.
  EXPECT_EQ(v.of(can::MessageKind::compass_field).rate_hz(3.0 + kRateWindowS + 0.1), 0.0);
}

TEST(GatewayHealthVerdict, NotSeenHealthyAndFaults) {
  const auto ids = can::default_scheme(false, 0);
  GatewayView v;
  EXPECT_EQ(judge(v).health, Health::not_seen);
  can::GatewayHealthMsg h;
  h.sensor_state = can::SensorState::ok;
  h.bus_state = can::BusState::active;
  h.calibration_file = can::CalibrationFileState::missing;  // a fresh install is no fault
  v.apply(can::encode(h, ids), ids, 0.0);
  EXPECT_EQ(judge(v).health, Health::healthy);
  h.sensor_state = can::SensorState::disconnected;
  v.apply(can::encode(h, ids), ids, 1.0);
  auto j = judge(v);
  EXPECT_EQ(j.health, Health::fault);
  ASSERT_EQ(j.faults.size(), 1u);
  EXPECT_NE(j.faults[0].find("disconnected"), std::string::npos);
  h.sensor_state = can::SensorState::ok;
  h.bus_state = can::BusState::bus_off;
  h.calibration_file = can::CalibrationFileState::corrupt;
  v.apply(can::encode(h, ids), ids, 2.0);
  j = judge(v);
  EXPECT_EQ(j.health, Health::fault);
  EXPECT_EQ(j.faults.size(), 2u);
}

}  // namespace
}  // namespace cgw::ctl
