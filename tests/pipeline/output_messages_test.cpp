#include "gateway/pipeline/output_messages.hpp"

#include <chrono>

#include <gtest/gtest.h>

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace output_messages_test {
namespace {

using cgw::can::SensorState;
using cgw::gateway::CarrierOutputs;
using cgw::gateway::OutputMessages;
using cgw::serial::LinkState;
using namespace std::chrono_literals;

CarrierOutputs outputs_at(std::chrono::milliseconds t, double heading) {
  CarrierOutputs o;
  o.sample_time = cgw::serial::Clock::time_point{} + t;
  o.heading_deg = heading;
  o.pitch_deg = 1.5;
  o.roll_deg = -2.0;
  o.field_body_uT = Eigen::Vector3d(20.0, -1.0, 45.0);
  o.field_sensor_uT = Eigen::Vector3d(21.0, -1.5, 44.0);
  o.compensated = true;
  return o;
}

TEST(OutputMessages, SensorStateFollowsLinkThenAlarm) {
  EXPECT_EQ(cgw::gateway::sensor_state(LinkState::disconnected, true), SensorState::disconnected);
  EXPECT_EQ(cgw::gateway::sensor_state(LinkState::no_data, false), SensorState::no_data);
  EXPECT_EQ(cgw::gateway::sensor_state(LinkState::connected, true), SensorState::device_alarm);
  EXPECT_EQ(cgw::gateway::sensor_state(LinkState::connected, false), SensorState::ok);
}

TEST(OutputMessages, NothingYetIsNotAvailable) {
  OutputMessages m;
  const auto h = m.heading(SensorState::no_data);
  EXPECT_FALSE(h.heading_deg);
  EXPECT_FALSE(h.pitch_deg);
  EXPECT_FALSE(h.compensated);
  EXPECT_EQ(h.sensor_state, SensorState::no_data);
  EXPECT_FALSE(m.field().x_body_uT);
  EXPECT_FALSE(m.field_raw().x_sensor_uT);
}

TEST(OutputMessages, FreshDataOnceThenNotAvailableUntilTheNextSample) {
  OutputMessages m;
  m.update(outputs_at(100ms, 123.45));
  const auto h1 = m.heading(SensorState::ok);
  ASSERT_TRUE(h1.heading_deg);
  EXPECT_DOUBLE_EQ(*h1.heading_deg, 123.45);
  EXPECT_TRUE(h1.compensated);
  // Slower input is not padded with repeats.
  const auto h2 = m.heading(SensorState::ok);
  EXPECT_FALSE(h2.heading_deg);
  EXPECT_EQ(h2.sensor_state, SensorState::ok);
  // Each message has its own freshness: the field still gets the sample once.
  const auto f = m.field();
  ASSERT_TRUE(f.z_body_uT);
  EXPECT_DOUBLE_EQ(*f.z_body_uT, 45.0);
  EXPECT_FALSE(m.field().z_body_uT);
  const auto r = m.field_raw();
  ASSERT_TRUE(r.x_sensor_uT);
  EXPECT_DOUBLE_EQ(*r.x_sensor_uT, 21.0);
  // Faster input is decimated: only the newest of several samples goes out.
  m.update(outputs_at(200ms, 10.0));
  m.update(outputs_at(300ms, 20.0));
  EXPECT_DOUBLE_EQ(*m.heading(SensorState::ok).heading_deg, 20.0);
}

TEST(OutputMessages, ADisconnectedSensorNeverShowsCachedValues) {
  OutputMessages m;
  m.update(outputs_at(100ms, 50.0));
  const auto h = m.heading(SensorState::disconnected);
  EXPECT_FALSE(h.heading_deg);
  EXPECT_EQ(h.sensor_state, SensorState::disconnected);
  // ... and the value it did not show is consumed, not replayed after the reconnect.
  EXPECT_FALSE(m.heading(SensorState::ok).heading_deg);
}

TEST(OutputMessages, CountersRollPerMessageSkippingTheNotAvailableValue) {
  OutputMessages m;
  for (int i = 0; i < 254; ++i)
    m.heading(SensorState::ok);
  EXPECT_EQ(m.heading(SensorState::ok).counter, 254);
  EXPECT_EQ(m.heading(SensorState::ok).counter, 0);
  EXPECT_EQ(m.field().counter, 0);  // independent counter
}

TEST(OutputMessages, LevelAssumedIsCarried) {
  OutputMessages m;
  auto o = outputs_at(100ms, 90.0);
  o.level_assumed = true;
  m.update(o);
  EXPECT_TRUE(m.heading(SensorState::ok).level_assumed);
}

}  // namespace

}  // namespace output_messages_test
