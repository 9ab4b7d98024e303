// The typed messages the gateway uses: round trips at limits and at not-available (nullopt),
// the IDs they land on, and the GatewayCommand decoding the gateway's command handler relies on.
#include "can/messages.hpp"

#include <optional>

#include <gtest/gtest.h>

#include "can/message_catalog.hpp"
#include "can/signal_codec.hpp"

namespace {

using namespace cgw::can;

constexpr IdScheme kNode2 = default_scheme(false, 2);

template <class M>
M round_trip(const M& m, const IdScheme& ids = kNode2) {
  const auto d = decode<M>(encode(m, ids), ids);
  EXPECT_TRUE(d.has_value());
  return d.value_or(M{});
}

void expect_near(std::optional<double> got, std::optional<double> want, double step) {
  ASSERT_EQ(got.has_value(), want.has_value());
  if (want) {
    EXPECT_NEAR(*got, *want, step / 2 + 1e-9);
  }
}

TEST(Messages, CompassHeadingAtLimitsTypicalAndNotAvailable) {
  const CompassHeadingMsg lo{0.0,   -90.0,           -180.0, HeadingReference::magnetic,
                             false, SensorState::ok, 0};
  const CompassHeadingMsg hi{
      359.99, 90.0, 180.0, HeadingReference::true_north, true, SensorState::device_alarm, 254};
  const CompassHeadingMsg na{std::nullopt,
                             std::nullopt,
                             std::nullopt,
                             HeadingReference::magnetic,
                             false,
                             SensorState::disconnected,
                             7};
  EXPECT_EQ(round_trip(lo), lo);
  EXPECT_EQ(round_trip(na), na);
  const CompassHeadingMsg got = round_trip(hi);
  expect_near(got.heading_deg, hi.heading_deg, 0.01);
  EXPECT_EQ(got.reference, HeadingReference::true_north);
  EXPECT_TRUE(got.compensated);
  EXPECT_EQ(got.sensor_state, SensorState::device_alarm);
  EXPECT_EQ(got.counter, 254);

  CompassHeadingMsg level{};
  level.heading_deg = 200.0;
  level.sensor_state = SensorState::ok;
  level.level_assumed = true;
  EXPECT_EQ(round_trip(level), level);
  EXPECT_TRUE(round_trip(level).level_assumed);

  CompassHeadingMsg typical{};
  typical.heading_deg = 123.456;
  typical.pitch_deg = -4.321;
  typical.roll_deg = 12.345;
  typical.compensated = true;
  typical.sensor_state = SensorState::ok;
  typical.counter = 42;
  const CompassHeadingMsg t = round_trip(typical);
  expect_near(t.heading_deg, 123.456, 0.01);
  expect_near(t.pitch_deg, -4.321, 0.01);
  expect_near(t.roll_deg, 12.345, 0.01);
}

TEST(Messages, HeadingOf360WrapsToZeroAndCounterWraps) {
  const CompassHeadingMsg m{359.999,         0.0, 0.0, HeadingReference::magnetic, true,
                            SensorState::ok, 255};
  const CompassHeadingMsg got = round_trip(m);
  ASSERT_TRUE(got.heading_deg);
  EXPECT_EQ(*got.heading_deg, 0.0);
  EXPECT_EQ(got.counter, 0);
  EXPECT_EQ(next_counter(253), 254);
  EXPECT_EQ(next_counter(254), 0);
}

TEST(Messages, FieldsAtLimitsAndNotAvailable) {
  const CompassFieldMsg f{-327.68, 327.66, std::nullopt, 9};
  EXPECT_EQ(round_trip(f).x_body_uT, -327.68);
  expect_near(round_trip(f).y_body_uT, 327.66, 0.01);
  EXPECT_EQ(round_trip(f).z_body_uT, std::nullopt);
  EXPECT_EQ(round_trip(f).counter, 9);
  // A field we cannot represent is not available, never clamped to a plausible number.
  EXPECT_EQ(round_trip(CompassFieldMsg{400.0, -400.0, 0.0, 0}).x_body_uT, std::nullopt);
  EXPECT_EQ(round_trip(CompassFieldMsg{400.0, -400.0, 0.0, 0}).y_body_uT, std::nullopt);

  const CompassFieldRawMsg r{std::nullopt, -0.01, 48.77, 254};
  const CompassFieldRawMsg got = round_trip(r);
  EXPECT_EQ(got.x_sensor_uT, std::nullopt);
  expect_near(got.y_sensor_uT, -0.01, 0.01);
  expect_near(got.z_sensor_uT, 48.77, 0.01);
  EXPECT_EQ(got.counter, 254);
}

TEST(Messages, CalibrationStatusAndResult) {
  const CalibrationStatusMsg s{CalibrationState::collecting, 37.5, 182.25, 1234, Reason::none};
  EXPECT_EQ(round_trip(s), s);
  const CalibrationStatusMsg na{CalibrationState::failed, std::nullopt, std::nullopt, std::nullopt,
                                Reason::insufficient_coverage};
  EXPECT_EQ(round_trip(na), na);
  const CalibrationStatusMsg big{CalibrationState::collecting, 150.0, 400.0, 100000, Reason::none};
  const CalibrationStatusMsg sat = round_trip(big);  // counts and progress saturate
  EXPECT_EQ(sat.progress_pct, 100.0);
  EXPECT_EQ(sat.coverage_deg, 360.0);
  EXPECT_EQ(sat.samples, 65534u);

  const CalibrationResultMsg r{5.0, -10.0, 0.0075, 4.095, Quality::good, true};
  const CalibrationResultMsg got = round_trip(r);
  expect_near(got.alpha_deg, 5.0, 0.001);
  expect_near(got.beta_deg, -10.0, 0.001);
  expect_near(got.sigma_alpha_deg, 0.0075, 0.0005);
  expect_near(got.sigma_beta_deg, 4.095, 0.0005);
  EXPECT_EQ(got.quality, Quality::good);
  EXPECT_TRUE(got.active);
  const CalibrationResultMsg limits{-32.768, 32.766, 0.0, 99.0, Quality::rejected, false};
  const CalibrationResultMsg gl = round_trip(limits);
  expect_near(gl.alpha_deg, -32.768, 0.001);
  expect_near(gl.beta_deg, 32.766, 0.001);
  expect_near(gl.sigma_beta_deg, 4.095, 0.0005);  // saturated: "at least 4.095 deg"
  EXPECT_EQ(round_trip(CalibrationResultMsg{40.0, std::nullopt, std::nullopt, std::nullopt,
                                            Quality::rejected, false})
                .alpha_deg,
            std::nullopt);
}

TEST(Messages, CommandAndAck) {
  const GatewayCommandMsg c{Opcode::set_declination, 254, -18000};
  EXPECT_EQ(round_trip(c), c);
  const GatewayCommandMsg extreme{Opcode::start_calibration, 0, -2147483647 - 1};
  EXPECT_EQ(round_trip(extreme), extreme);
  const GatewayCommandMsg no_arg{Opcode::abort_calibration, 3, std::nullopt};
  EXPECT_EQ(round_trip(no_arg), no_arg);

  const GatewayCommandAckMsg a{Opcode::commit_calibration, 77, CommandResult::not_authorized};
  EXPECT_EQ(round_trip(a), a);
  const GatewayCommandAckMsg unknown{static_cast<Opcode>(0x42), 1, CommandResult::unknown_opcode};
  EXPECT_EQ(round_trip(unknown), unknown);  // an unknown opcode is echoed as it came
  const GatewayCommandAckMsg malformed{std::nullopt, std::nullopt, CommandResult::malformed};
  EXPECT_EQ(round_trip(malformed), malformed);
}

TEST(Messages, Health) {
  const GatewayHealthMsg h{86400, SensorState::ok, BusState::passive, 10, 0, 254, 1};
  EXPECT_EQ(round_trip(h), h);
  const GatewayHealthMsg na{std::nullopt, SensorState::no_data, BusState::down, std::nullopt,
                            std::nullopt, std::nullopt,         std::nullopt};
  EXPECT_EQ(round_trip(na), na);
  const GatewayHealthMsg big{20000000, SensorState::ok, BusState::active, 1000, 0, 0, 500};
  const GatewayHealthMsg sat = round_trip(big);
  EXPECT_EQ(sat.uptime_s, 16777214u);
  EXPECT_EQ(sat.serial_lines_accepted, 254u);
  EXPECT_EQ(sat.commands_rejected, 126u);
  for (const CalibrationFileState f :
       {CalibrationFileState::ok, CalibrationFileState::missing, CalibrationFileState::other_sensor,
        CalibrationFileState::corrupt}) {
    GatewayHealthMsg m = h;
    m.calibration_file = f;
    EXPECT_EQ(round_trip(m), m);
  }
}

// Issue 12 "Counters that count": cumulative, full-width, wrapping; every raw value is a count.
TEST(Messages, CountersThatCountRoundTripAtEveryValueAndWrap) {
  for (const bool extended : {false, true}) {
    const IdScheme ids = default_scheme(extended, 2);
    const GatewayCountersMsg zero{};
    EXPECT_EQ(round_trip(zero, ids), zero);
    const GatewayCountersMsg high{20000u * 3600u * 24u, 0xFFFFFFFFu};  // 20,000 lines/s for a day
    EXPECT_EQ(round_trip(high, ids), high);
    const GatewayDropsMsg drops{1, 0xFFFF, 40000, 7};
    EXPECT_EQ(round_trip(drops, ids), drops);
  }
  const can_frame c = encode(GatewayCountersMsg{0x04030201u, 0xFFFFFFFFu}, kNode2);
  EXPECT_EQ(c.can_id, 0x582u);
  EXPECT_EQ(c.len, 8);
  const std::uint8_t want_c[8] = {0x01, 0x02, 0x03, 0x04, 0xFF, 0xFF, 0xFF, 0xFF};
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(c.data[i], want_c[i]) << i;
  const can_frame d = encode(GatewayDropsMsg{0x0102, 0x0304, 0x0506, 0xFFFF}, kNode2);
  EXPECT_EQ(d.can_id, 0x592u);
  const std::uint8_t want_d[8] = {0x02, 0x01, 0x04, 0x03, 0x06, 0x05, 0xFF, 0xFF};
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(d.data[i], want_d[i]) << i;
  // All ones is a count (0xFFFF frames dropped), not "not available".
  can_frame ones = d;
  for (auto& b : ones.data)
    b = 0xFF;
  const auto all = decode<GatewayDropsMsg>(ones, kNode2);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->can_rx_dropped_kernel, 0xFFFF);
  EXPECT_EQ(all->commands_rejected, 0xFFFF);
  EXPECT_FALSE(decode<GatewayDropsMsg>(c, kNode2));
  EXPECT_FALSE(decode<GatewayCountersMsg>(c, default_scheme(false, 3)));
}

// Issue 11, item 11: a 29-bit command from any sender decodes as ours and says who sent it; the
// ack is addressed back to it.
TEST(Messages, TwentyNineBitCommandFromAnySenderAndAckToIt) {
  const IdScheme ids = default_scheme(true, 0x23);
  for (const std::uint8_t sender : {std::uint8_t{0xF9}, std::uint8_t{0x22}}) {
    const can_frame f = encode(GatewayCommandMsg{Opcode::request_status, 4, 0}, ids, sender);
    EXPECT_EQ(f.can_id, (0x18EF2300u | sender) | CAN_EFF_FLAG);
    const CommandDecode d = decode_gateway_command(f, ids);
    EXPECT_EQ(d.status, CommandFrameStatus::ok);
    EXPECT_EQ(d.sender, sender);
    EXPECT_EQ(decode<GatewayCommandMsg>(f, ids), (GatewayCommandMsg{Opcode::request_status, 4, 0}));
    EXPECT_FALSE(decode_gateway_command(f, default_scheme(true, 0x24)).is_command());

    const GatewayCommandAckMsg a{Opcode::request_status, 4, CommandResult::ok};
    const can_frame ack = encode(a, ids, sender);
    EXPECT_EQ(ack.can_id, (0x18EF0023u | (std::uint32_t{sender} << 8)) | CAN_EFF_FLAG);
    EXPECT_EQ(decode<GatewayCommandAckMsg>(ack, ids), a);
    EXPECT_FALSE(decode_gateway_command(ack, ids).is_command());
  }
  // Malformed ones say their sender too (the ack of a remote frame goes back to it).
  can_frame rtr{};
  rtr.can_id = command_id(ids, 0x22) | CAN_RTR_FLAG;
  const CommandDecode r = decode_gateway_command(rtr, ids);
  EXPECT_EQ(r.status, CommandFrameStatus::remote_frame);
  EXPECT_EQ(r.sender, 0x22);
  // 11-bit IDs carry no sender.
  EXPECT_FALSE(decode_gateway_command(
                   encode(GatewayCommandMsg{Opcode::request_status, 4, 0}, kNode2, 0x22), kNode2)
                   .sender);
}

TEST(Messages, IdsFollowTheScheme) {
  EXPECT_EQ(encode(CompassHeadingMsg{}, default_scheme(false, 0)).can_id, 0x500u);
  EXPECT_EQ(encode(CompassFieldMsg{}, default_scheme(false, 0)).can_id, 0x510u);
  EXPECT_EQ(encode(GatewayHealthMsg{}, default_scheme(false, 15)).can_id, 0x57Fu);
  EXPECT_EQ(encode(GatewayCommandAckMsg{}, kNode2).can_id, 0x542u);
  const can_frame ext = encode(CompassHeadingMsg{}, default_scheme(true, 0x23));
  EXPECT_EQ(ext.can_id, 0x18FF4023u | CAN_EFF_FLAG);
  EXPECT_EQ(encode(GatewayCountersMsg{}, default_scheme(true, 0x23)).can_id,
            0x18FF4823u | CAN_EFF_FLAG);
  EXPECT_EQ(encode(GatewayDropsMsg{}, default_scheme(true, 0x23)).can_id,
            0x18FF4923u | CAN_EFF_FLAG);
}

TEST(Messages, DecodeRejectsOtherNodesMessagesAndFormats) {
  const can_frame f = encode(CompassHeadingMsg{}, kNode2);
  EXPECT_TRUE(decode<CompassHeadingMsg>(f, kNode2));
  EXPECT_FALSE(decode<CompassHeadingMsg>(f, default_scheme(false, 3)));
  EXPECT_FALSE(decode<CompassFieldMsg>(f, kNode2));
  EXPECT_FALSE(decode<CompassHeadingMsg>(f, default_scheme(true, 2)));
  can_frame short_frame = f;
  short_frame.len = 6;
  EXPECT_FALSE(decode<CompassHeadingMsg>(short_frame, kNode2));
}

TEST(GatewayCommandDecode, WellFormedCommand) {
  const can_frame f = encode(GatewayCommandMsg{Opcode::start_calibration, 9, 120}, kNode2);
  const CommandDecode d = decode_gateway_command(f, kNode2);
  EXPECT_EQ(d.status, CommandFrameStatus::ok);
  EXPECT_TRUE(d.is_command());
  EXPECT_FALSE(d.malformed());
  EXPECT_EQ(d.command.opcode, Opcode::start_calibration);
  EXPECT_EQ(d.command.sequence, 9);
  EXPECT_EQ(d.command.argument, 120);
  EXPECT_TRUE(is_known(*d.command.opcode));
}

TEST(GatewayCommandDecode, UnknownOpcodeIsWellFormedButUnknown) {
  const can_frame f = encode(GatewayCommandMsg{static_cast<Opcode>(200), 1, 0}, kNode2);
  const CommandDecode d = decode_gateway_command(f, kNode2);
  EXPECT_EQ(d.status, CommandFrameStatus::ok);
  ASSERT_TRUE(d.command.opcode);
  EXPECT_FALSE(is_known(*d.command.opcode));
  EXPECT_EQ(static_cast<int>(*d.command.opcode), 200);
}

TEST(GatewayCommandDecode, WrongLengthIsMalformedButEchoesWhatItCarries) {
  can_frame f = encode(GatewayCommandMsg{Opcode::request_status, 5, 0}, kNode2);
  f.len = 2;
  CommandDecode d = decode_gateway_command(f, kNode2);
  EXPECT_EQ(d.status, CommandFrameStatus::wrong_length);
  EXPECT_TRUE(d.malformed());
  EXPECT_EQ(d.command.opcode, Opcode::request_status);
  EXPECT_EQ(d.command.sequence, 5);
  EXPECT_EQ(d.command.argument, std::nullopt);

  f.len = 0;
  d = decode_gateway_command(f, kNode2);
  EXPECT_EQ(d.status, CommandFrameStatus::wrong_length);
  EXPECT_EQ(d.command.opcode, std::nullopt);
  EXPECT_EQ(d.command.sequence, std::nullopt);
  // The ack of such a frame: Opcode and Sequence not available, Result Malformed.
  const can_frame ack = encode(
      GatewayCommandAckMsg{d.command.opcode, d.command.sequence, CommandResult::malformed}, kNode2);
  EXPECT_EQ(ack.data[0], 0xFF);
  EXPECT_EQ(ack.data[1], 0xFF);
  EXPECT_EQ(ack.data[2], 5);
}

TEST(GatewayCommandDecode, RemoteFrameAndNotAvailableSequenceAreMalformed) {
  can_frame rtr{};
  rtr.can_id = can_id(MessageKind::gateway_command, kNode2) | CAN_RTR_FLAG;
  EXPECT_EQ(decode_gateway_command(rtr, kNode2).status, CommandFrameStatus::remote_frame);

  const can_frame na =
      encode(GatewayCommandMsg{Opcode::abort_calibration, std::nullopt, 0}, kNode2);
  const CommandDecode d = decode_gateway_command(na, kNode2);
  EXPECT_EQ(d.status, CommandFrameStatus::sequence_not_available);
  EXPECT_TRUE(d.malformed());
  EXPECT_FALSE(decode<GatewayCommandMsg>(na, kNode2));
}

TEST(GatewayCommandDecode, OtherFramesAreNotCommands) {
  const can_frame other_node =
      encode(GatewayCommandMsg{Opcode::abort_calibration, 1, 0}, default_scheme(false, 3));
  EXPECT_EQ(decode_gateway_command(other_node, kNode2).status, CommandFrameStatus::not_a_command);
  const can_frame ack = encode(GatewayCommandAckMsg{}, kNode2);
  EXPECT_FALSE(decode_gateway_command(ack, kNode2).is_command());
  can_frame err{};
  err.can_id = CAN_ERR_FLAG | can_id(MessageKind::gateway_command, kNode2);
  err.len = 8;
  EXPECT_FALSE(decode_gateway_command(err, kNode2).is_command());
  can_frame ext = encode(GatewayCommandMsg{Opcode::abort_calibration, 1, 0}, kNode2);
  ext.can_id |= CAN_EFF_FLAG;
  EXPECT_FALSE(decode_gateway_command(ext, kNode2).is_command());
}

}  // namespace
