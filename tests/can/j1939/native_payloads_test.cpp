// The native messages as J1939 payloads: byte for byte the native frames' data, decoded back
// through the native decoders; GatewayCommand payloads judged as the native command frames are.
#include "can/j1939/native_payloads.hpp"

#include <array>
#include <vector>

#include <gtest/gtest.h>

#include "can/id_scheme.hpp"
#include "can/j1939/j1939_catalog.hpp"
#include "can/j1939/j1939_codec.hpp"

namespace {

using namespace cgw::can;
using namespace cgw::can::j1939;

std::array<std::uint8_t, 8> frame_data(const can_frame& f) {
  std::array<std::uint8_t, 8> out{};
  for (std::size_t i = 0; i < 8; ++i)
    out[i] = f.data[i];
  return out;
}

// Native node 5, standard IDs: the payload must not depend on the scheme either.
const IdScheme kIds = default_scheme(false, 5);

const CompassHeadingMsg kHeading{.heading_deg = 123.456,
                                 .pitch_deg = -4.321,
                                 .roll_deg = 12.345,
                                 .reference = HeadingReference::true_north,
                                 .compensated = true,
                                 .sensor_state = SensorState::ok,
                                 .counter = 17,
                                 .level_assumed = false};
const CompassFieldMsg kField{18.523, -3.071, 44.914, 17};
const CompassFieldRawMsg kFieldRaw{18.77, -2.95, std::nullopt, 254};
const CalibrationStatusMsg kStatus{CalibrationState::collecting, 37.5, 182.25, 1234, Reason::none};
const CalibrationResultMsg kResult{4.9244, 9.9233, 0.0075, 0.0081, Quality::good, true};
const GatewayHealthMsg kHealth{.uptime_s = 86400,
                               .sensor_state = SensorState::ok,
                               .bus_state = BusState::active,
                               .serial_lines_accepted = 10,
                               .serial_lines_rejected = 1,
                               .can_frames_dropped = 0,
                               .commands_rejected = 2,
                               .calibration_file = CalibrationFileState::missing};
const GatewayCommandAckMsg kAck{Opcode::start_calibration, 9, CommandResult::rejected_in_state};
const GatewayCommandMsg kCommand{Opcode::set_declination, 12, -1250};

TEST(J1939NativePayloads, EqualTheNativeFramesData) {
  EXPECT_EQ(native_payload(kHeading), frame_data(encode(kHeading, kIds)));
  EXPECT_EQ(native_payload(kField), frame_data(encode(kField, kIds)));
  EXPECT_EQ(native_payload(kFieldRaw), frame_data(encode(kFieldRaw, kIds)));
  EXPECT_EQ(native_payload(kStatus), frame_data(encode(kStatus, kIds)));
  EXPECT_EQ(native_payload(kResult), frame_data(encode(kResult, kIds)));
  EXPECT_EQ(native_payload(kHealth), frame_data(encode(kHealth, kIds)));
  EXPECT_EQ(native_payload(kAck), frame_data(encode(kAck, kIds)));
  EXPECT_EQ(native_payload(kCommand), frame_data(encode(kCommand, kIds)));
}

TEST(J1939NativePayloads, GoldenPayloadsOfDocsCanProtocol) {
  // The candump excerpt of docs/can-protocol.md (same values): 500#3A3050FE69820211 etc.
  using B = std::array<std::uint8_t, 8>;
  EXPECT_EQ(native_payload(kHeading), (B{0x3A, 0x30, 0x50, 0xFE, 0x69, 0x82, 0x02, 0x11}));
  EXPECT_EQ(native_payload(kAck), (B{0x01, 0x09, 0x01, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(native_payload(kCommand), (B{0x07, 0x0C, 0xFF, 0xFF, 0x1E, 0xFB, 0xFF, 0xFF}));
  EXPECT_EQ(native_payload(kHealth), (B{0x80, 0x51, 0x01, 0x40, 0x14, 0x02, 0x00, 0x04}));
}

TEST(J1939NativePayloads, TheJ1939CodecLaysThemOutTheSameWay) {
  // The generic J1939 codec on the catalog entry gives the same bytes as the native codec.
  const J1939MessageSpec& m = spec_for_native(MessageKind::gateway_command_ack);
  const std::array<std::int64_t, 3> raw{1, 9, 1};
  EXPECT_EQ(encode_raw(m, raw), native_payload(kAck));
}

template <class M>
void expect_round_trip(const M& m) {
  const auto p = native_payload(m);
  const auto back = decode_native<M>(p);
  ASSERT_TRUE(back);
  EXPECT_EQ(native_payload(*back), p);  // quantised values re-encode to the same bytes
  EXPECT_FALSE(decode_native<M>(std::span<const std::uint8_t>(p.data(), 7)));
  const std::vector<std::uint8_t> longer(p.begin(), p.end());
  std::vector<std::uint8_t> nine = longer;
  nine.push_back(0xFF);
  EXPECT_FALSE(decode_native<M>(nine));
}

TEST(J1939NativePayloads, DecodeBackThroughTheNativeDecoders) {
  expect_round_trip(kHeading);
  expect_round_trip(kField);
  expect_round_trip(kFieldRaw);
  expect_round_trip(kStatus);
  expect_round_trip(kResult);
  expect_round_trip(kHealth);
  expect_round_trip(kAck);
  expect_round_trip(kCommand);
  const auto h = decode_native<CompassHeadingMsg>(native_payload(kHeading));
  EXPECT_NEAR(*h->heading_deg, 123.456, 0.005);
  EXPECT_EQ(h->reference, HeadingReference::true_north);
  EXPECT_EQ(h->counter, 17);
  const auto raw = decode_native<CompassFieldRawMsg>(native_payload(kFieldRaw));
  EXPECT_FALSE(raw->z_sensor_uT);
}

TEST(J1939NativePayloads, CommandPayloads) {
  const auto ok = decode_native_command(native_payload(kCommand));
  EXPECT_EQ(ok.status, CommandFrameStatus::ok);
  EXPECT_EQ(ok.command, kCommand);
  EXPECT_FALSE(ok.malformed());

  // Sequence 255: Malformed, echoing the opcode.
  const auto no_seq = decode_native_command(
      native_payload(GatewayCommandMsg{Opcode::start_calibration, std::nullopt, 0}));
  EXPECT_EQ(no_seq.status, CommandFrameStatus::sequence_not_available);
  EXPECT_TRUE(no_seq.malformed());
  EXPECT_EQ(no_seq.command.opcode, Opcode::start_calibration);
  EXPECT_FALSE(no_seq.command.sequence);
  EXPECT_FALSE(decode_native<GatewayCommandMsg>(
      native_payload(GatewayCommandMsg{Opcode::start_calibration, std::nullopt, 0})));

  // Short: wrong length, echoing what the bytes carried.
  const std::array<std::uint8_t, 2> two{0x01, 0x07};
  const auto short_cmd = decode_native_command(two);
  EXPECT_EQ(short_cmd.status, CommandFrameStatus::wrong_length);
  EXPECT_EQ(short_cmd.command.opcode, Opcode::start_calibration);
  EXPECT_EQ(short_cmd.command.sequence, 7);
  EXPECT_FALSE(short_cmd.command.argument);

  // Long (a J1939 payload may have up to 1785 bytes): wrong length, first 8 bytes echoed.
  std::vector<std::uint8_t> longer(12, 0xFF);
  const auto p = native_payload(kCommand);
  std::copy(p.begin(), p.end(), longer.begin());
  const auto long_cmd = decode_native_command(longer);
  EXPECT_EQ(long_cmd.status, CommandFrameStatus::wrong_length);
  EXPECT_EQ(long_cmd.command, kCommand);

  const auto empty = decode_native_command({});
  EXPECT_EQ(empty.status, CommandFrameStatus::wrong_length);
  EXPECT_FALSE(empty.command.opcode);

  // An opcode this version does not know is carried (answered UnknownOpcode by the gateway).
  const std::array<std::uint8_t, 8> unknown{0x63, 0x01, 0xFF, 0xFF, 0, 0, 0, 0};
  const auto u = decode_native_command(unknown);
  EXPECT_EQ(u.status, CommandFrameStatus::ok);
  ASSERT_TRUE(u.command.opcode);
  EXPECT_FALSE(is_known(*u.command.opcode));
}

}  // namespace
