// Frames written by others -- canboat's sample data, the research doc's canboatjs runs, its
// cansend example -- decode to what those tools say, and our encoders produce them bit for bit.
#include <string>

#include <gtest/gtest.h>

#include "can/candump_format.hpp"
#include "can/nmea2000/proprietary.hpp"
#include "can/nmea2000/standard_pgns.hpp"

namespace {

using namespace cgw::can;
using namespace cgw::can::n2k;

can_frame frame_of(const std::string& log_frame) {
  const CandumpParse p = parse_candump_line("(1.000000) can0 " + log_frame);
  EXPECT_EQ(p.kind, CandumpLineKind::frame) << log_frame;
  return p.record.frame;
}

TEST(N2kGolden, CanboatVesselHeadingSample) {
  // canboat sample 00,b2,7a,ff,7f,ff,7f,fd: heading 3.1410 rad, deviation/variation null,
  // Magnetic (research §1.2).
  const can_frame f = frame_of("09F11223#00B27AFF7FFF7FFD");
  const auto d = decode<VesselHeading>(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->message.sid, 0);
  EXPECT_NEAR(*d->message.heading_rad, 3.1410, 1e-9);
  EXPECT_FALSE(d->message.deviation_rad);
  EXPECT_FALSE(d->message.variation_rad);
  EXPECT_EQ(d->message.reference, DirectionReference::magnetic);
  EXPECT_EQ(format_log_frame(encode(d->message, N2kRoute{.source = 0x23})),
            "09F11223#00B27AFF7FFF7FFD");
}

TEST(N2kGolden, CanboatjsVesselHeading) {
  // research §4: canboatjs decodes it as heading 2.1555, Magnetic; its toPgn writes the same.
  const auto d = decode<VesselHeading>(frame_of("09F11223#003354FF7FFF7FFD"));
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d->message.heading_rad, 2.1555, 1e-9);
  EXPECT_EQ(
      format_log_frame(encode(
          VesselHeading{.sid = 0, .heading_rad = 2.1555, .reference = DirectionReference::magnetic},
          N2kRoute{.source = 0x23})),
      "09F11223#003354FF7FFF7FFD");
}

TEST(N2kGolden, ResearchAddressClaim) {
  // research §1.3: unique 12345, manufacturer 2046, function 140, class Navigation, Marine, AAC.
  const can_frame f = frame_of("18EEFF23#3930C0FF008C78C0");
  const auto d = decode<IsoAddressClaim>(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->id.pgn, 60928u);
  EXPECT_EQ(d->id.destination, 0xFF);
  EXPECT_EQ(d->id.priority, 6);
  const std::uint64_t name = d->message.name;
  EXPECT_EQ(name & 0x1FFFFF, 12345u);
  EXPECT_EQ((name >> 21) & 0x7FF, 2046u);
  EXPECT_EQ((name >> 40) & 0xFF, 140u);
  EXPECT_EQ((name >> 49) & 0x7F, 60u);
  EXPECT_EQ((name >> 60) & 0x7, 4u);
  EXPECT_EQ(name >> 63, 1u);
  EXPECT_EQ(format_log_frame(encode(d->message, N2kRoute{.source = 0x23})),
            "18EEFF23#3930C0FF008C78C0");
}

TEST(N2kGolden, ResearchCansendCommand) {
  // research §7: cansend vcan0 18EF23F9#FE9F0102FFFFFFFF -- mfr 2046 Marine, then 01 02.
  const can_frame f = frame_of("18EF23F9#FE9F0102FFFFFFFF");
  const N2kCommandDecode d = decode_calibration_command(f, 0x23);
  EXPECT_EQ(d.decode.status, CommandFrameStatus::ok);
  EXPECT_EQ(d.decode.command.opcode, Opcode::start_calibration);
  EXPECT_EQ(d.decode.command.sequence, 2);
  EXPECT_EQ(d.decode.command.argument, -1);  // 0xFFFFFFFF is -1; not available is 0x7FFFFFFF
  EXPECT_EQ(d.id.source, 0xF9);
}

TEST(N2kGolden, OurFramesForTheDocs) {
  // The frames docs and e2e tests quote (checked by hand against the catalog's layouts); a change
  // here is a wire-format change.
  const N2kRoute gw{.source = 0x23};
  EXPECT_EQ(format_log_frame(encode(RateOfTurn{.sid = 1, .rate_rad_s = 0.01}, gw)),
            "09F11323#0100E20400FFFFFF");
  EXPECT_EQ(format_log_frame(encode(
                Attitude{.sid = 1, .yaw_rad = -1.0, .pitch_rad = 0.1, .roll_rad = -0.05}, gw)),
            "0DF11923#01F0D8E8030CFEFF");
  EXPECT_EQ(format_log_frame(encode(
                MagneticVariation{
                    .sid = 1, .source = MagneticVariationSource::manual, .variation_rad = 0.0524},
                gw)),
            "1DF11A23#01F0FFFF0C02FFFF");
  EXPECT_EQ(
      format_log_frame(encode(
          CalibrationStatusMsg{CalibrationState::collecting, 50.0, 180.0, 300, Reason::none}, gw)),
      "18FF0523#FE9F4186702C01C0");
  EXPECT_EQ(format_log_frame(encode(CompassFieldMsg{20.0, -5.0, 40.0, 0}, gw)),
            "0CFF0123#FE9FD0070CFEA00F");
  EXPECT_EQ(
      format_log_frame(encode(GatewayCommandAckMsg{Opcode::start_calibration, 1, CommandResult::ok},
                              N2kRoute{.source = 0x23, .destination = 0xF9})),
      "18EFF923#FE9F010100FFFFFF");
}

}  // namespace
