// `compass-ctl adopt` after the ack: the adopted calibration is the first CalibrationResult
// (Active) the gateway announces; a CalibrationStatus with Reason StorageFailed means nothing
// changed; the words and JSON events of each. And AdoptMonitorEstimate framed by each profile
// with the access key as its argument.
#include "tools/compass-ctl/adoption.hpp"

#include <gtest/gtest.h>

#include "can/candump_format.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"

namespace cgw::ctl {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace adoption_test {
namespace {

using can::Opcode;

TEST(Adoption, TheAnnouncedResultIsTheAdoptedCalibration) {
  const auto ids = can::default_scheme(false, 0);
  GatewayView v;
  can::CalibrationStatusMsg st;
  st.state = can::CalibrationState::committed;
  v.apply(can::encode(st, ids), ids, 0.0);
  EXPECT_EQ(adoption_of(v), Adoption::pending) << "the view's result was cleared before";
  EXPECT_EQ(render_adoption(Adoption::pending, v), "");
  EXPECT_TRUE(adoption_events(Adoption::pending, v).empty());

  v.apply(can::encode(can::CalibrationResultMsg{2.61, -0.68, 0.14, 0.12, can::Quality::good, true},
                      ids),
          ids, 0.1);
  ASSERT_EQ(adoption_of(v), Adoption::adopted);
  EXPECT_EQ(render_adoption(Adoption::adopted, v),
            "result: alpha 2.610° ± 0.140°, beta -0.680° ± 0.120°, quality good, applied\n"
            "adopted: the mount monitor's estimate is applied and stored (`compass-ctl revert` "
            "goes back to the calibration it replaced)\n");
  const auto ev = adoption_events(Adoption::adopted, v);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0]["event"], "result");
  EXPECT_EQ(ev[0]["active"], true);
  EXPECT_EQ(ev[1]["event"], "adopted");
  EXPECT_NEAR(ev[1]["alpha_deg"].get<double>(), 2.61, 0.0005);
  EXPECT_NEAR(ev[1]["beta_deg"].get<double>(), -0.68, 0.0005);
}

TEST(Adoption, StorageFailedKeepsThePreviousCalibration) {
  const auto ids = can::default_scheme(false, 0);
  GatewayView v;
  can::CalibrationStatusMsg st;
  st.state = can::CalibrationState::committed;
  st.reason = can::Reason::storage_failed;
  v.apply(can::encode(st, ids), ids, 0.0);
  ASSERT_EQ(adoption_of(v), Adoption::storage_failed);
  EXPECT_EQ(render_adoption(Adoption::storage_failed, v),
            "not adopted: the calibration file could not be written — check the gateway's "
            "storage; the previous calibration stays applied\n");
  const auto ev = adoption_events(Adoption::storage_failed, v);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0]["event"], "error");
  // A result that is not applied (a swing's, Ready) is not an adoption either.
  GatewayView ready;
  ready.apply(
      can::encode(can::CalibrationResultMsg{3, -2, 0.02, 0.02, can::Quality::good, false}, ids),
      ids, 0.0);
  EXPECT_EQ(adoption_of(ready), Adoption::pending);
}

// Opcode 8, the sequence, and the key (4711 = 0x1267) little-endian in the argument bytes, as
// docs/can-protocol.md, docs/nmea2000.md and docs/j1939.md lay out every command.
TEST(Adoption, AdoptMonitorEstimateFramedByEachProfileWithTheKey) {
  const can::GatewayCommandMsg cmd{Opcode::adopt_monitor_estimate, 3, 4711};
  EXPECT_EQ(can::format_log_frame(
                make_native_profile(can::default_scheme(false, 0))->command_frame(cmd, 249)),
            "530#0803FFFF67120000");
  EXPECT_EQ(can::format_log_frame(
                make_native_profile(can::default_scheme(true, 7))->command_frame(cmd, 249)),
            "18EF07F9#0803FFFF67120000");
  EXPECT_EQ(can::format_log_frame(make_nmea2000_profile(35, 2046)->command_frame(cmd, 249)),
            "18EF23F9#FE9F080367120000");
  EXPECT_EQ(can::format_log_frame(make_j1939_profile(128, 2046)->command_frame(cmd, 249)),
            "18EF80F9#0803FFFF67120000");
}

}  // namespace
}  // namespace adoption_test

}  // namespace cgw::ctl
