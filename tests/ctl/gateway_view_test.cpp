// compass-ctl's GatewayView: frames of the node folded in, others ignored, rates, and the health
// verdict behind `compass-ctl status`'s exit status.
#include "tools/compass-ctl/gateway_view.hpp"

#include <gtest/gtest.h>

#include "tools/compass-ctl/view_text.hpp"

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

// `watch --json` names each message's rate as the catalog (and so the DBC) names the message.
TEST(GatewayView, WatchJsonNamesRatesAsTheDbcAndCarriesTheDrops) {
  const auto ids = can::default_scheme(false, 0);
  GatewayView v;
  can::GatewayDropsMsg d;
  d.can_rx_dropped_kernel = 7;
  d.commands_dropped_budget = 9;
  for (int i = 0; i <= 10; ++i) {
    v.apply(can::encode(can::CompassFieldMsg{1.0, 2.0, 3.0, 0}, ids), ids, 0.1 * i);
    v.apply(can::encode(d, ids), ids, 0.1 * i);
  }
  const auto j = watch_json(v, 1.0);
  ASSERT_TRUE(j.contains("rates_hz"));
  EXPECT_NEAR(j["rates_hz"]["CompassField"].get<double>(), 10.0, 0.01);
  EXPECT_TRUE(j["rates_hz"].contains("GatewayDrops"));
  EXPECT_FALSE(j["rates_hz"].contains("CompassHeading")) << "only messages seen";
  EXPECT_EQ(j["drops"]["can_rx_dropped_kernel"].get<int>(), 7);
  EXPECT_EQ(j["drops"]["commands_dropped_budget"].get<int>(), 9);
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
