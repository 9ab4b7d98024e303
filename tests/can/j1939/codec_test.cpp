// The generic J1939 codec: J1939-71's raw ranges, the not-available range of a parameter, which
// catalog message a PGN and addresses are, identifiers, payload lengths.
#include <array>
#include <vector>

#include <gtest/gtest.h>

#include "can/j1939/j1939_codec.hpp"

namespace {

using namespace cgw::can;
using namespace cgw::can::j1939;

TEST(J1939Codec, ParameterRangesOfWholeBytes) {
  EXPECT_EQ(parameter_range(8, 0), ParameterRange::valid);
  EXPECT_EQ(parameter_range(8, 250), ParameterRange::valid);
  EXPECT_EQ(parameter_range(8, 251), ParameterRange::reserved);
  EXPECT_EQ(parameter_range(8, 253), ParameterRange::reserved);
  EXPECT_EQ(parameter_range(8, 254), ParameterRange::error);
  EXPECT_EQ(parameter_range(8, 255), ParameterRange::not_available);

  EXPECT_EQ(parameter_range(16, 0xFAFF), ParameterRange::valid);
  EXPECT_EQ(parameter_range(16, 0xFB00), ParameterRange::reserved);
  EXPECT_EQ(parameter_range(16, 0xFDFF), ParameterRange::reserved);
  EXPECT_EQ(parameter_range(16, 0xFE00), ParameterRange::error);
  EXPECT_EQ(parameter_range(16, 0xFEFF), ParameterRange::error);
  EXPECT_EQ(parameter_range(16, 0xFF00), ParameterRange::not_available);
  EXPECT_EQ(parameter_range(16, 0xFFFF), ParameterRange::not_available);

  EXPECT_EQ(parameter_range(32, 0xFAFFFFFF), ParameterRange::valid);
  EXPECT_EQ(parameter_range(32, 0xFB000000), ParameterRange::reserved);
  EXPECT_EQ(parameter_range(32, 0xFE123456), ParameterRange::error);
  EXPECT_EQ(parameter_range(32, 0xFF000000), ParameterRange::not_available);
}

TEST(J1939Codec, ParameterRangesOfStatesAndOddLengths) {
  EXPECT_EQ(parameter_range(2, 0), ParameterRange::valid);
  EXPECT_EQ(parameter_range(2, 1), ParameterRange::valid);
  EXPECT_EQ(parameter_range(2, 2), ParameterRange::error);
  EXPECT_EQ(parameter_range(2, 3), ParameterRange::not_available);
  EXPECT_EQ(parameter_range(4, 14), ParameterRange::valid);
  EXPECT_EQ(parameter_range(4, 15), ParameterRange::not_available);
  // Only the signal's own bits count (sign-extended raw values of native signals).
  EXPECT_EQ(parameter_range(16, ~std::uint64_t{0}), ParameterRange::not_available);
}

TEST(J1939Codec, TheWholeNotAvailableRangeOfAParameterIsNotAvailable) {
  const J1939MessageSpec& vds = j1939_message_spec(J1939MessageKind::vehicle_direction_speed);
  const SignalSpec& bearing = vds.signals[0];
  EXPECT_EQ(interpret_parameter(bearing, 165, 0xFF00).status, SignalStatus::not_available);
  EXPECT_EQ(interpret_parameter(bearing, 165, 0xFFFF).status, SignalStatus::not_available);
  EXPECT_EQ(interpret_parameter(bearing, 165, 0xFE00).status, SignalStatus::out_of_range);
  EXPECT_EQ(interpret_parameter(bearing, 165, 0xFB00).status, SignalStatus::out_of_range);
  const SignalValue v = interpret_parameter(bearing, 165, 11520);
  EXPECT_EQ(v.status, SignalStatus::valid);
  EXPECT_DOUBLE_EQ(v.physical, 90.0);
  // Without an SPN the native rule holds: only the exact not-available raw value.
  EXPECT_EQ(interpret_parameter(bearing, 0, 0xFF00).status, SignalStatus::out_of_range);
  EXPECT_TRUE(is_numeric_parameter(vds, 0));
  const J1939MessageSpec& ssi = j1939_message_spec(J1939MessageKind::slope_sensor_information);
  EXPECT_FALSE(is_numeric_parameter(ssi, 3));  // a figure of merit: an enumeration
  EXPECT_FALSE(is_numeric_parameter(j1939_message_spec(J1939MessageKind::compass_heading), 0));
}

TEST(J1939Codec, EncodesUnusedBitsAsOnesAndDecodesBack) {
  const J1939MessageSpec& ack = j1939_message_spec(J1939MessageKind::gateway_command_ack);
  const std::array<std::int64_t, 3> raw{1, 9, 0};
  const Payload p = encode_raw(ack, raw);
  EXPECT_EQ(p, (Payload{0x01, 0x09, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  const DecodedSignals d = decode_signals(ack, p);
  ASSERT_EQ(d.count, 3u);
  EXPECT_EQ(d.values[0].raw, 1);
  EXPECT_EQ(d.values[1].raw, 9);
  EXPECT_EQ(d.values[2].raw, 0);
  // Bits beyond a short payload read as 1s: not available.
  const std::array<std::uint8_t, 1> one{0x01};
  const DecodedSignals s = decode_signals(ack, one);
  EXPECT_EQ(s.values[1].status, SignalStatus::not_available);
}

TEST(J1939Codec, EncodePhysicalUsesTheSignalRules) {
  const J1939MessageSpec& vds = j1939_message_spec(J1939MessageKind::vehicle_direction_speed);
  const std::array<std::optional<double>, 4> phys{90.0, std::nullopt, 600.0, -2500.0};
  const Payload p = encode_physical(vds, phys);
  // 90 deg = 11520; speed NA; pitch 600 deg beyond 301.99: NA; altitude -2500 m = raw 0.
  EXPECT_EQ(p, (Payload{0x00, 0x2D, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x00}));
}

TEST(J1939Codec, IdentifiesMessagesByPgnAndAddresses) {
  const std::uint8_t gw = 0x80;
  const auto kind_of = [](const J1939Id& id) {
    const J1939MessageSpec* m = identify(id, gw);
    return m ? std::string(m->name) : std::string("none");
  };
  EXPECT_EQ(kind_of({.pgn = 65256, .source = 0x80}), "VehicleDirectionSpeed");
  EXPECT_EQ(kind_of({.pgn = 65256, .source = 0x23}), "VehicleDirectionSpeed");  // any source
  EXPECT_EQ(kind_of({.pgn = 61459, .source = 0x10}), "SlopeSensorInformation");
  EXPECT_EQ(kind_of({.pgn = 0xFF40, .source = 0x80}), "CompassHeading");
  EXPECT_EQ(kind_of({.pgn = 0xFF40, .source = 0x81}), "none");  // another maker's 0xFF40
  EXPECT_EQ(kind_of({.pgn = 0xFF47, .source = 0x80}), "GatewayHealth");
  EXPECT_EQ(kind_of({.pgn = 0xFF43, .source = 0x80}), "none");
  EXPECT_EQ(kind_of({.pgn = 61184, .source = 0xF9, .destination = 0x80}), "GatewayCommand");
  EXPECT_EQ(kind_of({.pgn = 61184, .source = 0x42, .destination = 0x80}), "GatewayCommand");
  EXPECT_EQ(kind_of({.pgn = 61184, .source = 0x80, .destination = 0x42}), "GatewayCommandAck");
  EXPECT_EQ(kind_of({.pgn = 61184, .source = 0x42, .destination = 0x43}), "none");
  EXPECT_EQ(kind_of({.pgn = 65226, .source = 0x80}), "none");  // DM1: not in the catalog
}

TEST(J1939Codec, IdentifiersBetweenGatewayAndTool) {
  const auto id = [](J1939MessageKind k) { return id_for(j1939_message_spec(k), 0x80, 0xF9); };
  EXPECT_EQ(to_can_id(id(J1939MessageKind::vehicle_direction_speed)), 0x98FEE880u);
  EXPECT_EQ(to_can_id(id(J1939MessageKind::slope_sensor_information)), 0x8CF01380u);
  EXPECT_EQ(to_can_id(id(J1939MessageKind::compass_heading)), 0x8CFF4080u);
  EXPECT_EQ(to_can_id(id(J1939MessageKind::gateway_health)), 0x98FF4780u);
  EXPECT_EQ(to_can_id(id(J1939MessageKind::gateway_command)), 0x98EF80F9u);
  EXPECT_EQ(to_can_id(id(J1939MessageKind::gateway_command_ack)), 0x98EFF980u);
}

TEST(J1939Codec, PayloadLengths) {
  const J1939MessageSpec& vds = j1939_message_spec(J1939MessageKind::vehicle_direction_speed);
  const J1939MessageSpec& hdg = j1939_message_spec(J1939MessageKind::compass_heading);
  EXPECT_FALSE(accepts_length(vds, 7));
  EXPECT_TRUE(accepts_length(vds, 8));
  EXPECT_TRUE(accepts_length(vds, 9));  // a later revision's appended parameters are skipped
  EXPECT_FALSE(accepts_length(hdg, 7));
  EXPECT_TRUE(accepts_length(hdg, 8));
  EXPECT_FALSE(accepts_length(hdg, 9));  // native rule: another length is not that message
}

}  // namespace
