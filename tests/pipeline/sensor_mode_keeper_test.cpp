// SensorModeKeeper: the HMR3300 mode a session wants survives closed ports and reconnects, and
// no mode command (an NVM write) is sent when the device is already in the wanted mode.
#include "gateway/pipeline/sensor_mode_keeper.hpp"

#include <gtest/gtest.h>

namespace cgw::gateway {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace sensor_mode_keeper_test {
namespace {

using serial::LinkState;
using Write = SensorModeKeeper::Write;

constexpr auto kField = SensorOutput::field;
constexpr auto kAttitude = SensorOutput::attitude_only;

// A keeper whose device streams heading lines (*H) and has been switched to *M for a session.
SensorModeKeeper in_session() {
  SensorModeKeeper k;
  EXPECT_FALSE(k.on_sample(kAttitude));
  const auto w = k.want(SensorMode::field);
  EXPECT_EQ(w, (Write{SensorMode::field, 1}));
  EXPECT_FALSE(k.on_written(w->ticket, true));
  return k;
}

TEST(SensorModeKeeper, SwitchesAtOnceWhileTheDeviceStreamsAndOnlyOnce) {
  SensorModeKeeper k = in_session();
  // Lines the device sent before the switch took effect are no reason to switch again.
  EXPECT_FALSE(k.on_sample(kAttitude));
  EXPECT_FALSE(k.on_sample(kField));
  EXPECT_EQ(k.wanted(), SensorMode::field);
  const auto back = k.want(SensorMode::attitude);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->mode, SensorMode::attitude);
  EXPECT_FALSE(k.on_written(back->ticket, true));
  EXPECT_FALSE(k.wanted()) << "after the switch back the device is left alone";
  k.on_link(LinkState::disconnected);
  EXPECT_FALSE(k.on_sample(kField)) << "nothing owed: no write after a reconnect";
}

TEST(SensorModeKeeper, TheSwitchBackOwedWhileThePortIsClosedIsWrittenWhenItStreamsAgain) {
  SensorModeKeeper k = in_session();
  EXPECT_FALSE(k.on_sample(kField));
  k.on_link(LinkState::disconnected);
  EXPECT_FALSE(k.want(SensorMode::attitude)) << "the port is closed: nothing can be written";
  EXPECT_EQ(k.wanted(), SensorMode::attitude);
  k.on_link(LinkState::connected);
  const auto w = k.on_sample(kField);  // still in *M (NVM) after the reconnect
  ASSERT_TRUE(w);
  EXPECT_EQ(w->mode, SensorMode::attitude);
  EXPECT_FALSE(k.on_sample(kField)) << "one write in flight at a time";
  EXPECT_FALSE(k.on_written(w->ticket, true));
  EXPECT_FALSE(k.wanted());
}

TEST(SensorModeKeeper, NoSwitchBackWhenTheDeviceReturnsInHeadingMode) {
  SensorModeKeeper k = in_session();
  k.on_link(LinkState::disconnected);
  EXPECT_FALSE(k.want(SensorMode::attitude));
  k.on_link(LinkState::connected);
  EXPECT_FALSE(k.on_sample(kAttitude)) << "already in *H: an NVM write saved";
  EXPECT_FALSE(k.wanted());
}

TEST(SensorModeKeeper, AReconnectDuringASessionRewritesFieldModeOnlyIfTheDeviceLostIt) {
  SensorModeKeeper k = in_session();
  k.on_link(LinkState::disconnected);
  k.on_link(LinkState::connected);
  EXPECT_FALSE(k.on_sample(kField)) << "still in *M: nothing to write";
  k.on_link(LinkState::disconnected);
  k.on_link(LinkState::connected);
  const auto w = k.on_sample(kAttitude);  // back in *H (reset, replaced, power-cycled)
  ASSERT_TRUE(w);
  EXPECT_EQ(w->mode, SensorMode::field);
  EXPECT_FALSE(k.on_written(w->ticket, true));
  EXPECT_FALSE(k.on_sample(kAttitude));
}

TEST(SensorModeKeeper, AFailedWriteIsRetriedWhenTheDeviceStreamsAgain) {
  SensorModeKeeper k;
  EXPECT_FALSE(k.on_sample(kAttitude));
  const auto first = k.want(SensorMode::field);
  ASSERT_TRUE(first);
  EXPECT_FALSE(k.on_written(first->ticket, false)) << "no retry from inside the failure";
  k.on_link(LinkState::disconnected);
  k.on_link(LinkState::connected);
  const auto again = k.on_sample(kAttitude);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->mode, SensorMode::field);
  EXPECT_NE(again->ticket, first->ticket);
  EXPECT_FALSE(k.on_written(first->ticket, true)) << "a stale outcome is ignored";
  EXPECT_FALSE(k.on_written(again->ticket, true));
  EXPECT_EQ(k.wanted(), SensorMode::field);
}

TEST(SensorModeKeeper, AWishThatChangesDuringAWriteIsWrittenNext) {
  SensorModeKeeper k;
  EXPECT_FALSE(k.on_sample(kAttitude));
  const auto field = k.want(SensorMode::field);
  ASSERT_TRUE(field);
  EXPECT_FALSE(k.want(SensorMode::attitude)) << "waits for the write in flight";
  const auto back = k.on_written(field->ticket, true);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->mode, SensorMode::attitude);
}

TEST(SensorModeKeeper, NothingIsWrittenBeforeTheDeviceIsSeenStreaming) {
  // *S toggles streaming: written blindly to a stopped device it would start it and the
  // final *S would stop it again.
  SensorModeKeeper k;
  EXPECT_FALSE(k.want(SensorMode::field));
  k.on_link(LinkState::connected);
  const auto w = k.on_sample(kAttitude);
  ASSERT_TRUE(w);
  EXPECT_EQ(w->mode, SensorMode::field);
  EXPECT_FALSE(SensorModeKeeper{}.on_sample(SensorOutput::unknown));
}

}  // namespace
}  // namespace sensor_mode_keeper_test

}  // namespace cgw::gateway
