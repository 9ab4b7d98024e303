// The gateway's proprietary PGNs: the header, every message's round trip with the native typed
// structs, foreign frames, and the command decoder's malformed cases.
#include "can/nmea2000/proprietary.hpp"

#include <gtest/gtest.h>

namespace {

using namespace cgw::can;
using namespace cgw::can::n2k;

constexpr std::uint8_t kGw = 0x23;
constexpr std::uint8_t kTool = 0xF9;
const N2kRoute kBroadcast{.source = kGw};
const N2kRoute kToGateway{.source = kTool, .destination = kGw};
const N2kRoute kToTool{.source = kGw, .destination = kTool};

TEST(N2kProprietary, HeaderBytes) {
  EXPECT_EQ(proprietary_header(2046), 0x9FFE);  // FE 9F: research §1.4
  EXPECT_EQ(proprietary_header(135), 0x9887);   // Airmar
  const std::uint8_t bytes[2] = {0xFE, 0x9F};
  EXPECT_EQ(read_proprietary_header(bytes), (ProprietaryHeader{2046, 4}));
  EXPECT_FALSE(read_proprietary_header(std::span<const std::uint8_t>(bytes, 1)));
  const can_frame f = encode(CompassFieldMsg{1.0, 2.0, 3.0, 0}, kBroadcast, 1234);
  EXPECT_EQ(read_proprietary_header(payload_of_frame(f)), (ProprietaryHeader{1234, 4}));
  EXPECT_EQ(f.data[1] & 0x18, 0x18);  // the reserved bits are 1
}

TEST(N2kProprietary, Identifiers) {
  EXPECT_EQ(encode(GatewayCommandMsg{}, kToGateway).can_id, 0x18EF23F9u | CAN_EFF_FLAG);
  EXPECT_EQ(encode(GatewayCommandAckMsg{}, kToTool).can_id, 0x18EFF923u | CAN_EFF_FLAG);
  EXPECT_EQ(encode(CalibrationStatusMsg{}, kBroadcast).can_id, 0x18FF0523u | CAN_EFF_FLAG);
  const auto result = encode(CalibrationResultMsg{}, kBroadcast);
  EXPECT_EQ(result[0].can_id, 0x18FF0623u | CAN_EFF_FLAG);
  EXPECT_EQ(result[1].can_id, 0x18FF0823u | CAN_EFF_FLAG);
  EXPECT_EQ(encode(CompassFieldMsg{}, kBroadcast).can_id, 0x0CFF0123u | CAN_EFF_FLAG);
  EXPECT_EQ(encode(CompassFieldRawMsg{}, kBroadcast).can_id, 0x0CFF0223u | CAN_EFF_FLAG);
}

TEST(N2kProprietary, CommandRoundTrip) {
  const GatewayCommandMsg m{Opcode::set_declination, 7, -1234};
  const can_frame f = encode(m, kToGateway);
  const std::uint8_t want[8] = {0xFE, 0x9F, 0x07, 0x07, 0x2E, 0xFB, 0xFF, 0xFF};
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(f.data[i], want[i]) << i;
  const N2kCommandDecode d = decode_calibration_command(f, kGw);
  EXPECT_EQ(d.decode.status, CommandFrameStatus::ok);
  EXPECT_EQ(d.decode.command, m);
  EXPECT_EQ(d.id.source, kTool);
  const auto typed = decode_proprietary<GatewayCommandMsg>(f);
  ASSERT_TRUE(typed);
  EXPECT_EQ(typed->message, m);
  EXPECT_EQ(typed->id.destination, kGw);
}

TEST(N2kProprietary, AckRoundTrip) {
  const GatewayCommandAckMsg m{Opcode::commit_calibration, 9, CommandResult::not_authorized};
  const can_frame f = encode(m, kToTool);
  EXPECT_EQ(f.data[2], 4);
  EXPECT_EQ(f.data[3], 9);
  EXPECT_EQ(f.data[4], 4);
  for (int i = 5; i < 8; ++i)
    EXPECT_EQ(f.data[i], 0xFF);
  const auto d = decode_proprietary<GatewayCommandAckMsg>(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->message, m);
  EXPECT_EQ(d->id.destination, kTool);
  const GatewayCommandAckMsg malformed{std::nullopt, std::nullopt, CommandResult::malformed};
  EXPECT_EQ(decode_proprietary<GatewayCommandAckMsg>(encode(malformed, kToTool))->message,
            malformed);
}

TEST(N2kProprietary, StatusRoundTripInItsNarrowerFields) {
  const CalibrationStatusMsg m{CalibrationState::collecting, 42.5, 153.2, 1234, Reason::timeout};
  const can_frame f = encode(m, kBroadcast);
  const auto d = decode_proprietary<CalibrationStatusMsg>(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->message.state, m.state);
  EXPECT_DOUBLE_EQ(*d->message.progress_pct, 42.5);
  EXPECT_NEAR(*d->message.coverage_deg, 153.2, 1e-9);  // 0.1 deg steps
  EXPECT_EQ(d->message.samples, 1234u);
  EXPECT_EQ(d->message.reason, Reason::timeout);
  EXPECT_EQ(d->id.priority, 6);
  // Coverage and samples saturate like the native ones; 0.1 deg resolution.
  const auto sat = decode_proprietary<CalibrationStatusMsg>(
      encode(CalibrationStatusMsg{CalibrationState::committed, 150.0, 400.0, 70000, Reason::none},
             kBroadcast));
  EXPECT_DOUBLE_EQ(*sat->message.progress_pct, 100.0);
  EXPECT_DOUBLE_EQ(*sat->message.coverage_deg, 360.0);
  EXPECT_EQ(sat->message.samples, 65534u);
  EXPECT_NEAR(*decode_proprietary<CalibrationStatusMsg>(
                   encode(CalibrationStatusMsg{CalibrationState::idle, std::nullopt, 12.34,
                                               std::nullopt, Reason::none},
                          kBroadcast))
                   ->message.coverage_deg,
              12.3, 1e-9);
  // Not available: State raw 15, Reason raw 63, the rest all ones; bits 62-63 reserved.
  const can_frame na = encode(CalibrationStatusMsg{CalibrationState::idle, std::nullopt,
                                                   std::nullopt, std::nullopt, Reason::none},
                              kBroadcast);
  EXPECT_EQ(na.data[7], 0xC0);  // reason None (0) + reserved 11
  const auto dn = decode_proprietary<CalibrationStatusMsg>(na);
  EXPECT_FALSE(dn->message.progress_pct);
  EXPECT_FALSE(dn->message.coverage_deg);
  EXPECT_FALSE(dn->message.samples);
}

TEST(N2kProprietary, ResultIsTwoSelfDescribingFrames) {
  const CalibrationResultMsg m{1.234, -0.567, 0.012, 0.0345, Quality::poor, true};
  const std::array<can_frame, 2> f = encode(m, kBroadcast);
  const auto a = decode_calibration_result(f[0]);
  const auto b = decode_calibration_result_sigma(f[1]);
  ASSERT_TRUE(a);
  ASSERT_TRUE(b);
  EXPECT_NEAR(*a->message.alpha_deg, 1.234, 1e-9);
  EXPECT_NEAR(*a->message.beta_deg, -0.567, 1e-9);
  EXPECT_FALSE(a->message.sigma_alpha_deg);
  EXPECT_FALSE(b->message.alpha_deg);
  EXPECT_NEAR(*b->message.sigma_alpha_deg, 0.012, 1e-9);
  EXPECT_NEAR(*b->message.sigma_beta_deg, 0.0345, 1e-9);
  for (const auto& half : {a->message, b->message}) {
    EXPECT_EQ(half.quality, Quality::poor);
    EXPECT_TRUE(half.active);
  }
  // Each decoder takes only its own PGN.
  EXPECT_FALSE(decode_calibration_result(f[1]));
  EXPECT_FALSE(decode_calibration_result_sigma(f[0]));
  // Not available.
  const auto na = encode(CalibrationResultMsg{}, kBroadcast);
  EXPECT_FALSE(decode_calibration_result(na[0])->message.alpha_deg);
  EXPECT_FALSE(decode_calibration_result_sigma(na[1])->message.sigma_beta_deg);
}

TEST(N2kProprietary, FieldRoundTripWithoutCounter) {
  const CompassFieldMsg m{18.52, -3.07, 44.91, 17};
  const auto d = decode_proprietary<CompassFieldMsg>(encode(m, kBroadcast));
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d->message.x_body_uT, 18.52, 1e-9);
  EXPECT_NEAR(*d->message.y_body_uT, -3.07, 1e-9);
  EXPECT_NEAR(*d->message.z_body_uT, 44.91, 1e-9);
  EXPECT_EQ(d->message.counter, 0);  // not carried
  EXPECT_EQ(d->id.priority, 3);
  const CompassFieldRawMsg r{-327.68, 327.66, std::nullopt, 0};
  EXPECT_EQ(decode_proprietary<CompassFieldRawMsg>(encode(r, kBroadcast))->message, r);
  // Beyond the range: not available, as natively.
  EXPECT_FALSE(
      decode_proprietary<CompassFieldMsg>(encode(CompassFieldMsg{400.0, 0, 0, 0}, kBroadcast))
          ->message.x_body_uT);
}

TEST(N2kProprietary, ForeignFramesAreNotOurs) {
  const can_frame good = encode(CompassFieldMsg{1.0, 2.0, 3.0, 0}, kBroadcast);
  ASSERT_TRUE(decode_proprietary<CompassFieldMsg>(good));
  EXPECT_FALSE(decode_proprietary<CompassFieldMsg>(good, 135));  // another manufacturer code
  can_frame f = good;
  f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0x1F) | (2 << 5));  // industry 2
  EXPECT_FALSE(decode_proprietary<CompassFieldMsg>(f));
  f = good;
  f.len = 7;
  EXPECT_FALSE(decode_proprietary<CompassFieldMsg>(f));
  f = good;
  f.can_id |= CAN_RTR_FLAG;
  EXPECT_FALSE(decode_proprietary<CompassFieldMsg>(f));
  f = good;
  f.can_id = 0x20000004u | CAN_ERR_FLAG;
  EXPECT_FALSE(decode_proprietary<CompassFieldMsg>(f));
  EXPECT_FALSE(decode_proprietary<CompassFieldRawMsg>(good));  // another PGN
  EXPECT_FALSE(decode_proprietary<CalibrationStatusMsg>(good));
  // Frames of other manufacturers on the same PGN (e.g. Airmar 65285) are not our status.
  const can_frame airmar = encode(CalibrationStatusMsg{}, kBroadcast, 135);
  EXPECT_FALSE(decode_proprietary<CalibrationStatusMsg>(airmar));
}

TEST(N2kProprietary, MalformedCommandsAreStillCommands) {
  const can_frame good = encode(GatewayCommandMsg{Opcode::start_calibration, 5, 0}, kToGateway);

  can_frame shorter = good;
  shorter.len = 4;  // header, opcode, sequence: no argument
  N2kCommandDecode d = decode_calibration_command(shorter, kGw);
  EXPECT_EQ(d.decode.status, CommandFrameStatus::wrong_length);
  EXPECT_TRUE(d.decode.malformed());
  EXPECT_EQ(d.decode.command.opcode, Opcode::start_calibration);
  EXPECT_EQ(d.decode.command.sequence, 5);
  EXPECT_FALSE(d.decode.command.argument);
  EXPECT_EQ(d.id.source, kTool);  // whom to answer

  can_frame only_header = good;
  only_header.len = 2;
  d = decode_calibration_command(only_header, kGw);
  EXPECT_EQ(d.decode.status, CommandFrameStatus::wrong_length);
  EXPECT_FALSE(d.decode.command.opcode);
  EXPECT_FALSE(d.decode.command.sequence);

  can_frame no_sequence = good;
  no_sequence.data[3] = 0xFF;
  d = decode_calibration_command(no_sequence, kGw);
  EXPECT_EQ(d.decode.status, CommandFrameStatus::sequence_not_available);
  EXPECT_FALSE(decode_proprietary<GatewayCommandMsg>(no_sequence));

  can_frame remote = good;
  remote.can_id |= CAN_RTR_FLAG;
  remote.len = 0;
  d = decode_calibration_command(remote, kGw);
  EXPECT_EQ(d.decode.status, CommandFrameStatus::remote_frame);
  EXPECT_EQ(d.id.source, kTool);

  // An unknown opcode is well formed (the gateway answers UnknownOpcode).
  can_frame unknown = good;
  unknown.data[2] = 200;
  d = decode_calibration_command(unknown, kGw);
  EXPECT_EQ(d.decode.status, CommandFrameStatus::ok);
  EXPECT_FALSE(is_known(*d.decode.command.opcode));
}

TEST(N2kProprietary, OtherFramesAreNotCommands) {
  const can_frame good = encode(GatewayCommandMsg{Opcode::start_calibration, 5, 0}, kToGateway);
  EXPECT_FALSE(decode_calibration_command(good, 0x24).decode.is_command());      // another address
  EXPECT_FALSE(decode_calibration_command(good, kGw, 135).decode.is_command());  // other maker
  can_frame f = good;
  f.len = 1;  // too short to show a manufacturer code
  EXPECT_FALSE(decode_calibration_command(f, kGw).decode.is_command());
  f = good;
  f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0x1F) | (1 << 5));  // industry Highway
  EXPECT_FALSE(decode_calibration_command(f, kGw).decode.is_command());
  f = good;
  f.can_id = 0x20000004u | CAN_ERR_FLAG;
  EXPECT_FALSE(decode_calibration_command(f, kGw).decode.is_command());
  f = good;
  f.can_id = 0x530;  // the native command ID
  EXPECT_FALSE(decode_calibration_command(f, kGw).decode.is_command());
  // Our own ack (61184 to the tool) is not a command for us.
  const can_frame ack = encode(GatewayCommandAckMsg{}, kToTool);
  EXPECT_FALSE(decode_calibration_command(ack, kGw).decode.is_command());
  // A frame on another PGN addressed to us.
  f = good;
  f.can_id = to_can_id({.priority = 6, .pgn = 59904, .source = kTool, .destination = kGw});
  EXPECT_FALSE(decode_calibration_command(f, kGw).decode.is_command());
}

TEST(N2kProprietary, CatalogIdentifiesEveryMessage) {
  EXPECT_EQ(identify(encode(GatewayCommandMsg{}, kToGateway), kDefaultManufacturerCode, kGw)->kind,
            N2kMessageKind::calibration_command);
  EXPECT_EQ(identify(encode(GatewayCommandAckMsg{}, kToTool), kDefaultManufacturerCode, kGw)->kind,
            N2kMessageKind::calibration_command_ack);
  EXPECT_EQ(identify(encode(CompassFieldRawMsg{}, kBroadcast), kDefaultManufacturerCode, kGw)->kind,
            N2kMessageKind::compass_field_raw);
  EXPECT_EQ(identify(encode(CompassFieldRawMsg{}, kBroadcast), 135, kGw), nullptr);
  // 61184 between two other nodes is neither.
  EXPECT_EQ(identify(encode(GatewayCommandMsg{}, N2kRoute{.source = 1, .destination = 2}),
                     kDefaultManufacturerCode, kGw),
            nullptr);
}

}  // namespace
