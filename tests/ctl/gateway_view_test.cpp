// compass-ctl's GatewayView: frames of the node folded in, others ignored, rates, the health
// verdict behind `compass-ctl status`'s exit status, and the integrity report (CompassIntegrity
// pages) on the status and watch screens (golden file) and in their JSON.
#include "tools/compass-ctl/gateway_view.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/test_paths.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"
#include "tools/compass-ctl/view_text.hpp"

namespace cgw::ctl {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace gateway_view_test {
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

// ---- the integrity report ----------------------------------------------------------------

can::GatewayHealthMsg healthy_health(can::SensorState sensor = can::SensorState::ok) {
  can::GatewayHealthMsg h;
  h.sensor_state = sensor;
  h.bus_state = can::BusState::active;
  h.calibration_file = can::CalibrationFileState::ok;
  h.uptime_s = 1800;
  return h;
}

can::CompassIntegrityMountMsg mount(can::MountState state, double alpha, double beta,
                                    double turning) {
  return {state, alpha, beta, 0.14, 0.12, turning};
}

// A gateway with a committed calibration (alpha 1.00, beta -0.50) whose integrity pages are
// `pages`: every frame goes through the wire encoding and GatewayView::apply.
struct Scenario {
  std::string title;
  can::SensorState sensor = can::SensorState::ok;
  can::CompassIntegrityMountMsg mount;
  can::CompassIntegrityTiltMsg tilt;
  can::CompassIntegrityDisturbanceMsg disturbance;
};

GatewayView view_of(const Scenario& sc) {
  const auto ids = can::default_scheme(false, 0);
  GatewayView v;
  double t = 10.0;
  const auto fold = [&](const can_frame& f) {
    EXPECT_TRUE(v.apply(f, ids, t));
    t += 0.01;
  };
  fold(can::encode(healthy_health(sc.sensor), ids));
  can::CalibrationStatusMsg st;
  st.state = can::CalibrationState::committed;
  st.samples = 180;
  fold(can::encode(st, ids));
  fold(can::encode(can::CalibrationResultMsg{1.0, -0.5, 0.021, 0.018, can::Quality::good, true},
                   ids));
  fold(can::encode(sc.mount, ids));
  fold(can::encode(sc.tilt, ids));
  fold(can::encode(sc.disturbance, ids));
  return v;
}

// `status`'s verdict on the native bus: the GatewayHealth rule and the integrity notes.
HealthVerdict native_verdict(const GatewayView& v) {
  return make_native_profile(can::default_scheme(false, 0))->judge(v, 10.1);
}

std::vector<Scenario> integrity_scenarios() {
  using can::MountState;
  std::vector<Scenario> out;
  {
    Scenario s;
    s.title = "a calibration file without a swing: nothing monitored";
    s.mount = {};  // NoReference, no estimate
    s.disturbance.disturbances = 0;
    out.push_back(s);
  }
  {
    Scenario s;
    s.title = "just after the commit: not enough turning yet, no tilt sensor";
    s.mount.state = MountState::unknown;
    s.mount.window_turning_deg = 730.0;
    s.disturbance = {false, 0.1, -0.2, 0.15, 0};
    out.push_back(s);
  }
  {
    Scenario s;
    s.title = "after half an hour of driving: consistent, the tilt agrees";
    s.mount = mount(MountState::consistent, 1.02, -0.48, 2880.0);
    s.tilt = {1.1, -0.4, 0.3, 0.25, false};
    s.disturbance = {false, -0.2, 0.3, 0.15, 2};
    out.push_back(s);
  }
  {
    Scenario s;
    s.title = "after a remount, under a steel bridge: shift, disagreement, disturbance";
    s.sensor = can::SensorState::field_disturbed;
    s.mount = mount(MountState::shift_suspected, 2.61, -0.68, 4320.0);
    s.tilt = {1.1, -0.4, 0.3, 0.25, true};
    s.disturbance = {true, 4.9, -2.1, 14.2, 3};
    out.push_back(s);
  }
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void expect_golden(const std::string& name, const std::string& got) {
  const std::string path = cgw::test::source_dir() + "/tests/data/ctl/" + name;
  if (std::getenv("CGW_UPDATE_GOLDEN")) std::ofstream(path) << got;
  EXPECT_EQ(got, read_file(path)) << path;
}

TEST(GatewayView, IntegrityPagesLandInTheirOwnSlots) {
  const auto ids = can::default_scheme(false, 0);
  GatewayView v;
  const auto m = mount(can::MountState::shift_suspected, 2.61, -0.68, 4320.0);
  EXPECT_EQ(v.apply(can::encode(m, ids), ids, 0.0), can::MessageKind::compass_integrity);
  ASSERT_TRUE(v.integrity_mount);
  EXPECT_FALSE(v.integrity_tilt);
  EXPECT_FALSE(v.integrity_disturbance);
  EXPECT_EQ(v.integrity_mount->state, can::MountState::shift_suspected);
  EXPECT_NEAR(*v.integrity_mount->alpha_deg, 2.61, 0.005);
  v.apply(can::encode(can::CompassIntegrityDisturbanceMsg{true, 4.9, -2.1, 14.2, 3}, ids), ids,
          0.1);
  ASSERT_TRUE(v.integrity_disturbance);
  EXPECT_TRUE(v.integrity_disturbance->disturbed);
  EXPECT_EQ(v.integrity_disturbance->disturbances, 3u);
  EXPECT_EQ(v.of(can::MessageKind::compass_integrity).count, 2u);
}

// The decision of docs/compass-ctl.md: the integrity conditions are notes, the exit stays 0.
TEST(GatewayHealthVerdict, IntegrityConditionsAreNotesNotFaults) {
  const auto sc = integrity_scenarios();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto j = native_verdict(view_of(sc[i]));
    EXPECT_EQ(j.health, Health::healthy) << sc[i].title;
    EXPECT_TRUE(j.notes.empty()) << sc[i].title;
  }
  const auto j = native_verdict(view_of(sc[3]));
  EXPECT_EQ(j.health, Health::healthy);
  EXPECT_TRUE(j.faults.empty());
  ASSERT_EQ(j.notes.size(), 3u);  // the disturbance once, as the sensor state says it
  EXPECT_EQ(j.notes[0], "sensor: magnetic disturbance (the heading is the measured one, degraded)");
  EXPECT_NE(j.notes[1].find("mount shift suspected"), std::string::npos);
  EXPECT_NE(j.notes[1].find("compass-ctl adopt"), std::string::npos);
  EXPECT_EQ(j.notes[2], "the magnetic and the tilt-based mount estimates disagree");

  // The Disturbance page alone (a GatewayHealth from before the flag was raised) says it too.
  auto page_only = sc[3];
  page_only.sensor = can::SensorState::ok;
  const auto p = native_verdict(view_of(page_only));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_EQ(p.notes[2], "magnetic field disturbed: the heading is the measured one, degraded");
  // A real sensor fault next to them is still a fault.
  auto lost = sc[3];
  lost.sensor = can::SensorState::disconnected;
  EXPECT_EQ(native_verdict(view_of(lost)).health, Health::fault);
}

TEST(GatewayView, StatusWaitsForTheIntegrityPagesOrAnOldGatewaysSilence) {
  const auto ids = can::default_scheme(false, 0);
  GatewayView v;
  EXPECT_FALSE(integrity_settled(v, 100.0)) << "nothing seen yet";
  v.apply(can::encode(healthy_health(), ids), ids, 10.0);
  v.apply(can::encode(mount(can::MountState::consistent, 1, 0, 1500), ids), ids, 10.2);
  v.apply(can::encode(can::CompassIntegrityTiltMsg{}, ids), ids, 10.2);
  EXPECT_FALSE(integrity_settled(v, 10.3));
  v.apply(can::encode(can::CompassIntegrityDisturbanceMsg{}, ids), ids, 10.3);
  EXPECT_TRUE(integrity_settled(v, 10.3));
  GatewayView old;  // a gateway that sends no CompassIntegrity
  old.apply(can::encode(healthy_health(), ids), ids, 10.0);
  EXPECT_FALSE(integrity_settled(old, 10.0 + kIntegrityWaitS - 0.01));
  EXPECT_TRUE(integrity_settled(old, 10.0 + kIntegrityWaitS));
}

TEST(IntegrityScreens, StatusAndWatchMatchTheGoldenFile) {
  std::string status, watch;
  for (const auto& sc : integrity_scenarios()) {
    const GatewayView v = view_of(sc);
    status += "# " + sc.title + "\n" + render_status(v, native_verdict(v), 10.0, "node 0 on vcan0");
    watch += "# " + sc.title + "\n" + render_watch(v, 10.1, "node 0 on vcan0");
  }
  expect_golden("integrity_status.golden", status);
  expect_golden("integrity_watch.golden", watch);
}

TEST(IntegrityScreens, JsonCarriesThePagesNumbersAndWords) {
  const auto sc = integrity_scenarios();
  const GatewayView v = view_of(sc[3]);
  const auto j = status_json(v, native_verdict(v), 10.0);
  EXPECT_EQ(j["health"], "healthy");
  EXPECT_EQ(j["notes"].size(), 3u);
  const auto& in = j["integrity"];
  EXPECT_EQ(in["mount"]["state"], "ShiftSuspected");
  EXPECT_NEAR(in["mount"]["alpha_deg"].get<double>(), 2.61, 0.005);
  EXPECT_NEAR(in["mount"]["sigma_beta_deg"].get<double>(), 0.12, 0.005);
  EXPECT_NEAR(in["mount"]["window_turning_deg"].get<double>(), 4320.0, 0.5);
  EXPECT_EQ(in["mount"]["words"], mount_words(*v.integrity_mount, v.result));
  EXPECT_EQ(in["tilt"]["estimates_disagree"], true);
  EXPECT_EQ(in["disturbance"]["disturbed"], true);
  EXPECT_NEAR(in["disturbance"]["heading_sigma_deg"].get<double>(), 14.2, 0.025);
  EXPECT_EQ(in["disturbance"]["disturbances"], 3);
  EXPECT_EQ(watch_json(v, 10.1)["integrity"], in) << "watch shows the same object";
  // Not available is null, not a number.
  const auto none = status_json(view_of(sc[0]), native_verdict(view_of(sc[0])), 10.0);
  EXPECT_EQ(none["integrity"]["mount"]["state"], "NoReference");
  EXPECT_TRUE(none["integrity"]["mount"]["alpha_deg"].is_null());
  EXPECT_TRUE(none["integrity"]["disturbance"]["heading_sigma_deg"].is_null());
  // Before any page: null.
  EXPECT_TRUE(status_json(GatewayView{}, HealthVerdict{}, 1.0)["integrity"].is_null());
}

}  // namespace
}  // namespace gateway_view_test

}  // namespace cgw::ctl
