// compass-ctl's NMEA 2000 and J1939 profile adapters: golden frames captured from the gateway
// (tests/data/ctl/*.log, the excerpts of docs/nmea2000.md and docs/j1939.md) folded into the
// view, command frames as the docs give them, acks to another tool ignored, and the health
// verdict of `status` per profile.
#include "tools/compass-ctl/ctl_profile.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "can/candump_format.hpp"
#include "can/j1939/j1939_id.hpp"
#include "can/j1939/native_payloads.hpp"
#include "can/nmea2000/proprietary.hpp"
#include "can/nmea2000/standard_pgns.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/compass-ctl/command_exchange.hpp"

namespace cgw::ctl {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace ctl_profile_test {
namespace {

using can::CommandResult;
using can::Opcode;

std::vector<can_frame> golden(const std::string& file) {
  std::ifstream in(cgw::test::source_dir() + "/tests/data/ctl/" + file);
  std::vector<can_frame> out;
  std::string line;
  while (std::getline(in, line)) {
    const auto p = can::parse_candump_line(line);
    if (p.kind == can::CandumpLineKind::frame) out.push_back(p.record.frame);
  }
  return out;
}

can_frame frame_from(std::string_view text) {
  const auto p = can::parse_candump_line(std::string("(0.0) vcan0 ") + std::string(text));
  EXPECT_EQ(p.kind, can::CandumpLineKind::frame) << text;
  return p.record.frame;
}

GatewayView fold_all(CtlProfile& p, const std::vector<can_frame>& frames, double t0 = 0.0) {
  GatewayView v;
  double t = t0;
  for (const auto& f : frames) {
    p.fold(f, v, t);
    t += 0.01;
  }
  return v;
}

TEST(Nmea2000CtlProfile, GoldenFramesOfTheGatewayFillTheView) {
  const auto frames = golden("n2k_gateway.log");
  ASSERT_EQ(frames.size(), 14u);
  const auto p = make_nmea2000_profile(35, 2046);
  const GatewayView v = fold_all(*p, frames);
  ASSERT_TRUE(v.heading);
  EXPECT_NEAR(*v.heading->heading_deg, 0.1744 * 180.0 / 3.141592653589793, 1e-9);
  EXPECT_EQ(v.heading->reference, can::HeadingReference::magnetic);
  EXPECT_NEAR(*v.heading->pitch_deg, 0.0, 1e-12);
  EXPECT_FALSE(v.heading_flags_known);
  ASSERT_TRUE(v.field_raw);  // another maker's 65282 and another node's 127250 change nothing
  EXPECT_NEAR(*v.field_raw->x_sensor_uT, 19.70, 1e-9);
  EXPECT_NEAR(*v.field_raw->y_sensor_uT, -3.47, 1e-9);
  EXPECT_NEAR(*v.field_raw->z_sensor_uT, 45.00, 1e-9);
  ASSERT_TRUE(v.field);
  EXPECT_NEAR(*v.field->x_body_uT, 19.70, 1e-9);
  ASSERT_TRUE(v.status);
  EXPECT_EQ(v.status->state, can::CalibrationState::idle);
  ASSERT_TRUE(v.result);  // both halves came
  EXPECT_FALSE(v.result->alpha_deg);
  EXPECT_FALSE(v.result->sigma_alpha_deg);
  EXPECT_FALSE(v.result->active);
  ASSERT_TRUE(v.heartbeat);
  EXPECT_EQ(v.heartbeat->controller1_state, can::n2k::ControllerState::error_active);
  EXPECT_FALSE(v.health);
  // Rates named as the NMEA 2000 catalog names the messages (the ack is the exchange's).
  std::vector<std::string> names;
  for (const auto& [n, s] : v.by_name)
    names.push_back(n);
  EXPECT_EQ(names, (std::vector<std::string>{"Attitude", "CalibrationResult",
                                             "CalibrationResultSigma", "CalibrationStatus",
                                             "CompassField", "CompassFieldRaw", "Heartbeat",
                                             "MagneticVariation", "RateOfTurn", "VesselHeading"}));
  EXPECT_EQ(v.by_name.at("CompassFieldRaw").count, 1u);
  EXPECT_EQ(v.by_name.at("VesselHeading").count, 1u);
}

TEST(Nmea2000CtlProfile, ResultShownOnlyWithItsSigmas) {
  const auto p = make_nmea2000_profile(35, 2046);
  GatewayView v;
  can::CalibrationResultMsg r{3.012, -1.5, 0.021, 0.018, can::Quality::good, false};
  const auto pair = can::n2k::encode(r, can::n2k::N2kRoute{35, 255, std::nullopt});
  EXPECT_FALSE(p->fold(pair[0], v, 1.0));
  EXPECT_FALSE(v.result);
  EXPECT_EQ(p->fold(pair[1], v, 1.01), can::MessageKind::calibration_result);
  ASSERT_TRUE(v.result);
  EXPECT_NEAR(*v.result->alpha_deg, 3.012, 0.0005);
  EXPECT_NEAR(*v.result->sigma_beta_deg, 0.018, 0.0005);
  EXPECT_EQ(v.result->quality, can::Quality::good);
}

TEST(Nmea2000CtlProfile, CommandFrameAndAckAddressedToThisToolOnly) {
  const auto p = make_nmea2000_profile(35, 2046);
  // docs/nmea2000.md: StartCalibration seq 1 from 249 to 35.
  const can_frame cmd = p->command_frame({Opcode::start_calibration, 1, 0}, 249);
  EXPECT_EQ(can::format_log_frame(cmd), "18EF23F9#FE9F010100000000");
  const can_frame ack = frame_from("18EFF923#FE9F060100FFFFFF");
  const auto a = p->ack_in(ack, 249);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->opcode, Opcode::request_status);
  EXPECT_EQ(a->sequence, 1);
  EXPECT_EQ(a->result, CommandResult::ok);
  EXPECT_FALSE(p->ack_in(ack, 248));                                      // another tool's
  EXPECT_FALSE(p->ack_in(frame_from("18EFF924#FE9F060100FFFFFF"), 249));  // another node's
  EXPECT_FALSE(p->ack_in(frame_from("18EFF923#8998060100FFFFFF"), 249));  // another maker's

  CommandExchange ex(*p, 249);
  ex.start(Opcode::request_status, 0, 1, 0.0);
  EXPECT_FALSE(ex.on_frame(frame_from("18EFF823#FE9F060100FFFFFF"), 0.1).done);
  EXPECT_TRUE(ex.on_frame(ack, 0.1).done);
}

TEST(Nmea2000CtlProfile, HealthFromHeartbeatAndHeadingPresence) {
  const auto p = make_nmea2000_profile(35, 2046);
  GatewayView v;
  EXPECT_EQ(p->judge(v, 0.0).health, Health::not_seen);
  const can::n2k::N2kRoute gw{35, 255, std::nullopt};
  can::n2k::VesselHeading h;
  h.heading_rad = 1.0;
  can::n2k::Heartbeat hb;
  p->fold(can::n2k::encode(hb, gw), v, 0.0);
  p->fold(can::n2k::encode(h, gw), v, 0.05);
  EXPECT_TRUE(p->status_complete(v, 0.1) == false);  // no status/result yet
  EXPECT_EQ(p->judge(v, 0.1).health, Health::healthy);
  // The compass goes away: 127250 keeps coming, without a heading, for over a second.
  h.heading_rad.reset();
  for (int i = 1; i <= 15; ++i)
    p->fold(can::n2k::encode(h, gw), v, 0.05 + 0.1 * i);
  const auto verdict = p->judge(v, 1.6);
  EXPECT_EQ(verdict.health, Health::fault);
  ASSERT_EQ(verdict.faults.size(), 1u);
  EXPECT_NE(verdict.faults[0].find("Vessel Heading carries no heading"), std::string::npos);
  // An error-passive controller is a fault too, in words.
  hb.controller1_state = can::n2k::ControllerState::error_passive;
  h.heading_rad = 2.0;
  p->fold(can::n2k::encode(h, gw), v, 1.7);
  p->fold(can::n2k::encode(hb, gw), v, 1.7);
  const auto passive = p->judge(v, 1.8);
  ASSERT_EQ(passive.faults.size(), 1u);
  EXPECT_EQ(passive.faults[0], "CAN bus: error passive");
}

TEST(J1939CtlProfile, GoldenFramesOfTheGatewayFillTheViewAndDm1FromBam) {
  const auto frames = golden("j1939_gateway.log");
  ASSERT_EQ(frames.size(), 10u);
  const auto p = make_j1939_profile(128, 2046);
  GatewayView v = fold_all(*p, frames);
  ASSERT_TRUE(v.heading);
  EXPECT_NEAR(*v.heading->heading_deg, 18.0, 1e-9);  // not node 0x81's 100°
  EXPECT_EQ(v.heading->sensor_state, can::SensorState::ok);
  EXPECT_TRUE(v.heading_flags_known);
  ASSERT_TRUE(v.status);
  EXPECT_EQ(v.status->state, can::CalibrationState::idle);
  ASSERT_TRUE(v.dm1);
  ASSERT_EQ(v.dm1->active().size(), 2u);
  EXPECT_EQ(v.dm1->active()[0].spn, 520192u);
  EXPECT_EQ(v.dm1->active()[0].fmi, 9);
  EXPECT_EQ(v.dm1->active()[1].spn, 520195u);
  EXPECT_EQ(v.by_name.count("VehicleDirectionSpeed"), 1u);
  EXPECT_EQ(v.by_name.count("SlopeSensorInformation"), 1u);
  EXPECT_EQ(v.by_name.count("CompassHeading"), 1u);
  EXPECT_EQ(v.by_name.count("DM1"), 1u);
  EXPECT_EQ(v.by_name.count("GatewayCommandAck"), 0u);

  // No GatewayHealth yet: not seen. With a healthy one, DM1's "no valid data" is the fault and
  // "no calibration" only a note.
  EXPECT_EQ(p->judge(v, 6.0).health, Health::not_seen);
  can::GatewayHealthMsg h;
  h.sensor_state = can::SensorState::ok;
  h.calibration_file = can::CalibrationFileState::missing;
  const auto payload = can::j1939::native_payload(h);
  p->fold(can::j1939::make_frame({6, can::j1939::kPgnGatewayHealth, 128, 255}, payload), v, 6.0);
  const auto verdict = p->judge(v, 6.0);
  EXPECT_EQ(verdict.health, Health::fault);
  EXPECT_EQ(verdict.faults,
            std::vector<std::string>{"compass sends no valid data (SPN 520192 FMI 9)"});
  EXPECT_EQ(verdict.notes,
            std::vector<std::string>{"no calibration, or calibration stale (SPN 520195 FMI 13)"});
  // A DM1 with only the calibration DTC: healthy.
  p->fold(frame_from("18FECA80#04FF03F0ED01FFFF"), v, 7.0);
  ASSERT_EQ(v.dm1->active().size(), 1u);
  EXPECT_EQ(p->judge(v, 7.0).health, Health::healthy);
}

TEST(J1939CtlProfile, CommandFrameAndAckAddressedToThisToolOnly) {
  const auto p = make_j1939_profile(128, 2046);
  // The native layout (bytes 2-3 reserved, 1s), as in docs/j1939.md's captured RequestStatus.
  EXPECT_EQ(can::format_log_frame(p->command_frame({Opcode::start_calibration, 1, 0}, 249)),
            "18EF80F9#0101FFFF00000000");
  const can_frame ack = frame_from("18EFF980#060100FFFFFFFFFF");
  ASSERT_TRUE(p->ack_in(ack, 249));
  EXPECT_EQ(p->ack_in(ack, 249)->opcode, Opcode::request_status);
  EXPECT_FALSE(p->ack_in(ack, 250));
  EXPECT_FALSE(p->ack_in(frame_from("18EFF981#060100FFFFFFFFFF"), 249));
  p->set_gateway(0x81);
  EXPECT_TRUE(p->ack_in(frame_from("18EFF981#060100FFFFFFFFFF"), 249));
}

// Issue 15: the CompassIntegrity pages on 0xFF4A fill the view page by page, and the integrity
// DTCs of DM1 read in words.
TEST(J1939CtlProfile, IntegrityPagesFillTheViewAndItsDtcsReadInWords) {
  const auto p = make_j1939_profile(128, 2046);
  GatewayView v;
  can::CompassIntegrityMountMsg mount;
  mount.state = can::MountState::shift_suspected;
  mount.alpha_deg = 2.61;
  mount.window_turning_deg = 2880.0;
  can::CompassIntegrityTiltMsg tilt;
  tilt.alpha_deg = 1.1;
  tilt.estimates_disagree = true;
  can::CompassIntegrityDisturbanceMsg dist;
  dist.disturbed = true;
  dist.heading_sigma_deg = 14.2;
  dist.disturbances = 3;
  const can::j1939::J1939Id id{6, can::j1939::kPgnCompassIntegrity, 128, 255};
  EXPECT_EQ(p->fold(can::j1939::make_frame(id, can::j1939::native_payload(mount)), v, 1.0),
            can::MessageKind::compass_integrity);
  p->fold(can::j1939::make_frame(id, can::j1939::native_payload(tilt)), v, 1.1);
  p->fold(can::j1939::make_frame(id, can::j1939::native_payload(dist)), v, 1.2);
  ASSERT_TRUE(v.integrity_mount);
  EXPECT_EQ(v.integrity_mount->state, can::MountState::shift_suspected);
  EXPECT_NEAR(*v.integrity_mount->alpha_deg, 2.61, 0.01);
  ASSERT_TRUE(v.integrity_tilt);
  EXPECT_TRUE(v.integrity_tilt->estimates_disagree);
  ASSERT_TRUE(v.integrity_disturbance);
  EXPECT_TRUE(v.integrity_disturbance->disturbed);
  EXPECT_EQ(v.integrity_disturbance->disturbances, 3u);
  EXPECT_EQ(v.of(can::MessageKind::compass_integrity).count, 3u);
  EXPECT_EQ(v.by_name.at("CompassIntegrity").count, 3u);
  // Another node's page changes nothing.
  GatewayView other;
  p->fold(can::j1939::make_frame({6, can::j1939::kPgnCompassIntegrity, 0x81, 255},
                                 can::j1939::native_payload(mount)),
          other, 1.3);
  EXPECT_FALSE(other.integrity_mount);

  // DM1 with the three integrity DTCs (amber lamp on, BAM-sized: folded as one payload here).
  can::j1939::DiagnosticMessage dm;
  dm.lamps.amber_warning = can::j1939::Lamp::on;
  dm.add({520197, 13, 1});
  dm.add({520197, 2, 1});
  dm.add({520198, 2, 4});
  std::array<std::uint8_t, can::j1939::kMaxDmBytes> buf{};
  const std::size_t n = can::j1939::encode_dm(dm, buf);
  ASSERT_GT(n, 8u);
  // Through the transport protocol as the kernel sends it: TP.CM BAM, then TP.DT packets.
  const auto packets = static_cast<std::uint8_t>((n + 6) / 7);
  const std::array<std::uint8_t, 8> cm{
      0x20, static_cast<std::uint8_t>(n), 0, packets, 0xFF, 0xCA, 0xFE, 0x00};
  p->fold(can::j1939::make_frame({7, can::j1939::kPgnTpConnectionManagement, 128, 255}, cm), v,
          2.0);
  for (std::uint8_t k = 0; k < packets; ++k) {
    std::array<std::uint8_t, 8> dt{};
    dt.fill(0xFF);
    dt[0] = static_cast<std::uint8_t>(k + 1);
    for (std::size_t i = 0; i < 7 && k * 7u + i < n; ++i)
      dt[1 + i] = buf[k * 7u + i];
    p->fold(can::j1939::make_frame({7, can::j1939::kPgnTpDataTransfer, 128, 255}, dt), v, 2.1);
  }
  ASSERT_TRUE(v.dm1);
  ASSERT_EQ(v.dm1->active().size(), 3u);
  can::GatewayHealthMsg h;
  h.sensor_state = can::SensorState::ok;
  h.calibration_file = can::CalibrationFileState::ok;
  p->fold(can::j1939::make_frame({6, can::j1939::kPgnGatewayHealth, 128, 255},
                                 can::j1939::native_payload(h)),
          v, 2.2);
  const auto verdict = p->judge(v, 2.3);
  std::vector<std::string> words = verdict.faults;
  words.insert(words.end(), verdict.notes.begin(), verdict.notes.end());
  EXPECT_EQ(words.size(), 3u);
  for (const std::string expected :
       {"mount shift suspected: the calibration no longer fits (SPN 520197 FMI 13)",
        "magnetic and tilt estimates of the mount disagree (SPN 520197 FMI 2)",
        "magnetic field disturbed: heading degraded (SPN 520198 FMI 2)"}) {
    EXPECT_NE(std::find(words.begin(), words.end(), expected), words.end()) << expected;
  }
  // Notes, as on the native bus (docs/compass-ctl.md "Health and integrity"): status exits 0.
  EXPECT_TRUE(verdict.faults.empty());
  EXPECT_EQ(verdict.health, Health::healthy);
}

}  // namespace
}  // namespace ctl_profile_test

}  // namespace cgw::ctl
