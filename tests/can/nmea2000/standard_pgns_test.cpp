// The typed standard PGNs: round trips, not-available and error values, range rules, lengths,
// and the fast-packet PGNs (Product Information, PGN List) through encoder and assembler.
#include "can/nmea2000/standard_pgns.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "can/nmea2000/pgn_list.hpp"
#include "can/nmea2000/product_information.hpp"

namespace {

using namespace cgw::can::n2k;
constexpr double kPi = std::numbers::pi;
const N2kRoute kGateway{.source = 0x23};

std::span<const std::uint8_t> bytes_of(const can_frame& f) {
  return {f.data, f.len};
}

void expect_near(std::optional<double> got, std::optional<double> want, double tol) {
  ASSERT_EQ(got.has_value(), want.has_value());
  if (want) {
    EXPECT_NEAR(*got, *want, tol);
  }
}

TEST(N2kStandardPgns, VesselHeadingRoundTrip) {
  const VesselHeading m{.sid = 17,
                        .heading_rad = 1.2345,
                        .deviation_rad = -0.0123,
                        .variation_rad = 0.2468,
                        .reference = DirectionReference::true_north};
  const can_frame f = encode(m, kGateway);
  EXPECT_EQ(f.can_id, 0x09F11223u | CAN_EFF_FLAG);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[7], 0xFC);  // reserved bits 1, reference True
  const auto d = decode<VesselHeading>(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->id.source, 0x23);
  EXPECT_EQ(d->id.priority, 2);
  EXPECT_EQ(d->message.sid, 17);
  expect_near(d->message.heading_rad, 1.2345, 1e-12);  // multiples of the resolution
  expect_near(d->message.deviation_rad, -0.0123, 1e-12);
  expect_near(d->message.variation_rad, 0.2468, 1e-12);
  EXPECT_EQ(d->message.reference, DirectionReference::true_north);
}

TEST(N2kStandardPgns, VesselHeadingNotAvailable) {
  const can_frame f =
      encode(VesselHeading{.reference = DirectionReference::not_available}, kGateway);
  const std::uint8_t want[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0xFF, 0x7F, 0xFF};
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(f.data[i], want[i]) << i;
  const auto d = decode<VesselHeading>(f);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->message.sid);
  EXPECT_FALSE(d->message.heading_rad);
  EXPECT_FALSE(d->message.deviation_rad);
  EXPECT_FALSE(d->message.variation_rad);
  EXPECT_EQ(d->message.reference, DirectionReference::not_available);
}

TEST(N2kStandardPgns, HeadingIsReducedToOneTurn) {
  const auto heading = [](double rad) {
    return decode<VesselHeading>(encode(VesselHeading{.heading_rad = rad}, kGateway))
        ->message.heading_rad;
  };
  expect_near(heading(2 * kPi + 0.5), 0.5, 5e-5);
  expect_near(heading(-0.25), 2 * kPi - 0.25, 5e-5);
  expect_near(heading(20 * kPi + 1.0), 1.0, 5e-5);
  expect_near(heading(6.28315), 0.0, 5e-5);  // rounds past 6.2831: wraps to 0, not 6.2832
  expect_near(heading(6.2831), 6.2831, 5e-5);
  EXPECT_FALSE(heading(std::nan("")));
  EXPECT_FALSE(heading(std::numeric_limits<double>::infinity()));
}

TEST(N2kStandardPgns, SignedAnglesAreReducedToHalfTurns) {
  const auto variation = [](double rad) {
    return decode<VesselHeading>(encode(VesselHeading{.variation_rad = rad}, kGateway))
        ->message.variation_rad;
  };
  expect_near(variation(kPi + 0.1), -kPi + 0.1, 5e-5);
  expect_near(variation(-3.1415), -3.1415, 5e-5);
  // pi itself: raw 31416 would be past canboat's range, so it is sent as -3.1415 (= -pi + 0.9e-4).
  const auto at_pi = variation(kPi);
  ASSERT_TRUE(at_pi);
  EXPECT_NEAR(std::remainder(*at_pi - kPi, 2 * kPi), 0.0, 1e-4);
}

TEST(N2kStandardPgns, ErrorValuesDecodeAsNotAValue) {
  // 0xFFFE heading, 0x7FFE deviation/variation, SID 254 (error), reference 2 = Error (a name).
  can_frame f = encode(VesselHeading{}, kGateway);
  const std::uint8_t payload[8] = {0xFE, 0xFE, 0xFF, 0xFE, 0x7F, 0xFE, 0x7F, 0xFE};
  std::copy(std::begin(payload), std::end(payload), f.data);
  const auto d = decode<VesselHeading>(f);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->message.sid);
  EXPECT_FALSE(d->message.heading_rad);
  EXPECT_FALSE(d->message.deviation_rad);
  EXPECT_FALSE(d->message.variation_rad);
  EXPECT_EQ(d->message.reference, DirectionReference::error);
  // SID 253 (reserved) and heading raw 62832 (past 2 pi) are not values either.
  f.data[0] = 253;
  f.data[1] = 62832 & 0xFF;
  f.data[2] = 62832 >> 8;
  EXPECT_FALSE(decode<VesselHeading>(f)->message.sid);
  EXPECT_FALSE(decode<VesselHeading>(f)->message.heading_rad);
}

TEST(N2kStandardPgns, DecodeChecksIdentifierAndLength) {
  can_frame f = encode(VesselHeading{.heading_rad = 1.0}, kGateway);
  f.len = 7;
  EXPECT_FALSE(decode<VesselHeading>(f));
  f.len = 8;
  EXPECT_FALSE(decode<RateOfTurn>(f));
  f.can_id |= CAN_RTR_FLAG;
  EXPECT_FALSE(decode<VesselHeading>(f));
  f.can_id = 0x123;
  EXPECT_FALSE(decode<VesselHeading>(f));
  f = encode(VesselHeading{.heading_rad = 1.0}, kGateway);
  EXPECT_TRUE(decode_payload<VesselHeading>(bytes_of(f)));
  EXPECT_FALSE(decode_payload<VesselHeading>(bytes_of(f).first(6)));
}

TEST(N2kStandardPgns, RateOfTurnRoundTripAndLimits) {
  const auto rate = [](std::optional<double> r) {
    const can_frame f = encode(RateOfTurn{.sid = 1, .rate_rad_s = r}, kGateway);
    EXPECT_EQ(f.can_id, 0x09F11323u | CAN_EFF_FLAG);
    EXPECT_EQ(f.data[5], 0xFF);  // reserved
    EXPECT_EQ(f.data[7], 0xFF);
    return decode<RateOfTurn>(f)->message.rate_rad_s;
  };
  expect_near(rate(0.0123), 0.0123, 1.6e-8);
  expect_near(rate(-0.5), -0.5, 1.6e-8);
  expect_near(rate(67.108863875), 67.108863875, 1.6e-8);
  expect_near(rate(-67.10886396875), -67.10886396875, 1.6e-8);
  EXPECT_FALSE(rate(67.2));  // beyond the range: not available, never clamped
  EXPECT_FALSE(rate(-67.2));
  EXPECT_FALSE(rate(std::nullopt));
  // 3.125e-8 rad/s per bit: 1 rad/s = 32e6.
  const can_frame one = encode(RateOfTurn{.sid = 0, .rate_rad_s = 1.0}, kGateway);
  EXPECT_EQ(one.data[1] | one.data[2] << 8 | one.data[3] << 16 | one.data[4] << 24, 32000000);
}

TEST(N2kStandardPgns, AttitudeRoundTrip) {
  const Attitude m{.sid = 5, .yaw_rad = -1.2345, .pitch_rad = 0.0523, .roll_rad = -0.1047};
  const can_frame f = encode(m, kGateway);
  EXPECT_EQ(f.can_id, 0x0DF11923u | CAN_EFF_FLAG);
  EXPECT_EQ(f.data[7], 0xFF);
  const auto d = decode<Attitude>(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->id.priority, 3);
  EXPECT_EQ(d->message.sid, 5);
  expect_near(d->message.yaw_rad, -1.2345, 5e-5);
  expect_near(d->message.pitch_rad, 0.0523, 5e-5);
  expect_near(d->message.roll_rad, -0.1047, 5e-5);
  // Pitch beyond canboat's range is not available (a measurement is not wrapped).
  EXPECT_FALSE(decode<Attitude>(encode(Attitude{.pitch_rad = 3.2}, kGateway))->message.pitch_rad);
  const auto na = decode<Attitude>(encode(Attitude{}, kGateway));
  EXPECT_EQ(na->message, Attitude{});
}

TEST(N2kStandardPgns, MagneticVariationRoundTrip) {
  const MagneticVariation m{.sid = 3,
                            .source = MagneticVariationSource::manual,
                            .age_of_service_days = 20454,
                            .variation_rad = -0.0524};
  const can_frame f = encode(m, kGateway);
  EXPECT_EQ(f.can_id, 0x1DF11A23u | CAN_EFF_FLAG);
  EXPECT_EQ(f.data[1], 0xF0);  // source Manual, 4 reserved bits
  EXPECT_EQ(f.data[6], 0xFF);
  EXPECT_EQ(f.data[7], 0xFF);
  const auto d = decode<MagneticVariation>(f);
  EXPECT_EQ(d->message.sid, 3);
  EXPECT_EQ(d->message.source, MagneticVariationSource::manual);
  EXPECT_EQ(d->message.age_of_service_days, 20454);
  expect_near(d->message.variation_rad, -0.0524, 1e-12);
  const auto na = decode<MagneticVariation>(encode(MagneticVariation{}, kGateway));
  EXPECT_FALSE(na->message.age_of_service_days);
  EXPECT_FALSE(na->message.variation_rad);
  EXPECT_EQ(na->message.source, MagneticVariationSource::manual);
}

TEST(N2kStandardPgns, HeartbeatRoundTrip) {
  const Heartbeat m{.interval_ms = 60000,
                    .sequence_counter = 252,
                    .controller1_state = ControllerState::error_passive,
                    .controller2_state = ControllerState::not_available,
                    .equipment_status = EquipmentStatus::fault};
  const can_frame f = encode(m, kGateway);
  EXPECT_EQ(f.can_id, 0x1DF01123u | CAN_EFF_FLAG);  // 126993, priority 7
  EXPECT_EQ(f.data[0] | f.data[1] << 8, 6000);      // 0.01 s steps
  EXPECT_EQ(f.data[3], 0b11011101);                 // reserved 11, fault 01, NA 11, passive 01
  EXPECT_EQ(f.data[4], 0xFF);
  EXPECT_EQ(decode<Heartbeat>(f)->message, m);
  EXPECT_EQ(next_heartbeat_sequence(251), 252);
  EXPECT_EQ(next_heartbeat_sequence(252), 0);
  // The interval is sent in 10 ms steps.
  EXPECT_EQ(
      decode<Heartbeat>(encode(Heartbeat{.interval_ms = 2504}, kGateway))->message.interval_ms,
      2500u);
  EXPECT_FALSE(
      decode<Heartbeat>(encode(Heartbeat{.interval_ms = 700000}, kGateway))->message.interval_ms);
}

TEST(N2kStandardPgns, IsoAcknowledgementLayout) {
  const IsoAcknowledgement m{.control = IsoControl::nak, .pgn = 130306};
  const can_frame f = encode(m, N2kRoute{.source = 0x23, .destination = 0xF9});
  EXPECT_EQ(f.can_id, 0x18E8F923u | CAN_EFF_FLAG);
  const std::uint8_t want[8] = {0x01, 0xFF, 0xFF, 0xFF, 0xFF, 0x02, 0xFD, 0x01};
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(f.data[i], want[i]) << i;
  const auto d = decode<IsoAcknowledgement>(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->id.destination, 0xF9);
  EXPECT_EQ(d->message, m);
}

TEST(N2kStandardPgns, IsoRequestIsThreeBytesAndAcceptsPadding) {
  const can_frame f = encode(IsoRequest{126996}, N2kRoute{.source = 0xF9, .destination = 0x23});
  EXPECT_EQ(f.can_id, 0x18EA23F9u | CAN_EFF_FLAG);
  ASSERT_EQ(f.len, 3);
  EXPECT_EQ(f.data[0], 0x14);
  EXPECT_EQ(f.data[1], 0xF0);
  EXPECT_EQ(f.data[2], 0x01);
  EXPECT_EQ(decode<IsoRequest>(f)->message.pgn, 126996u);
  can_frame padded = f;
  padded.len = 8;
  for (int i = 3; i < 8; ++i)
    padded.data[i] = 0xFF;
  EXPECT_EQ(decode<IsoRequest>(padded)->message.pgn, 126996u);
  padded.len = 2;
  EXPECT_FALSE(decode<IsoRequest>(padded));
}

TEST(N2kStandardPgns, AddressClaimCarriesTheNameLittleEndian) {
  const can_frame f = encode(IsoAddressClaim{0xC0788C00FFC03039ull}, N2kRoute{.source = 0x23});
  EXPECT_EQ(f.can_id, 0x18EEFF23u | CAN_EFF_FLAG);
  EXPECT_EQ(f.data[0], 0x39);
  EXPECT_EQ(f.data[7], 0xC0);
  EXPECT_EQ(decode<IsoAddressClaim>(f)->message.name, 0xC0788C00FFC03039ull);
}

TEST(N2kStandardPgns, PriorityCanBeOverridden) {
  const can_frame f = encode(VesselHeading{}, N2kRoute{.source = 1, .priority = 5});
  EXPECT_EQ(decode<VesselHeading>(f)->id.priority, 5);
}

// ---- fast-packet PGNs ---------------------------------------------------------------------

template <class Frames>
std::optional<FastPacketMessage> reassemble(const Frames& frames) {
  FastPacketAssembler a;
  std::optional<FastPacketMessage> done;
  auto t = FastPacketAssembler::Clock::time_point{};
  for (const can_frame& f : frames.view()) {
    t += std::chrono::milliseconds(1);
    done = a.push(*parse_can_id(f.can_id), f, t);
  }
  return done;
}

TEST(N2kStandardPgns, ProductInformationRoundTrip) {
  const ProductInformation p{.nmea2000_version = 2100,
                             .product_code = 4660,
                             .model_id = "compass-gateway",
                             .software_version = "0.1.0",
                             .model_version = "rev A",
                             .model_serial_code = "CGW-000123",
                             .certification_level = 1,
                             .load_equivalency = 2};
  const N2kPayload payload = to_payload(p);
  ASSERT_EQ(payload.size, 134u);
  EXPECT_EQ(payload.bytes[0], 0x34);  // 2100 = 0x0834
  EXPECT_EQ(payload.bytes[4], 'c');
  EXPECT_EQ(payload.bytes[4 + 15], 0xFF);  // padding after "compass-gateway"
  EXPECT_EQ(payload.bytes[35], 0xFF);
  EXPECT_EQ(payload.bytes[132], 1);
  EXPECT_EQ(payload.bytes[133], 2);

  FastPacketEncoder enc;
  enc.set_next_sequence(ProductInformation::kPgn, 3);
  const FastPacketFrames frames = encode(p, kGateway, enc);
  ASSERT_EQ(frames.count, 20u);
  EXPECT_EQ(frames.frames[0].can_id, 0x19F01423u | CAN_EFF_FLAG);
  EXPECT_EQ(frames.frames[0].data[0], 0x60);
  EXPECT_EQ(frames.frames[0].data[1], 134);
  const auto done = reassemble(frames);
  ASSERT_TRUE(done);
  const auto d = decode_product_information(*done);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->message, p);
  EXPECT_EQ(d->id.source, 0x23);
}

TEST(N2kStandardPgns, ProductTextsAreTruncatedAndUnpadded) {
  ProductInformation p;
  p.model_id = "0123456789012345678901234567890123456789";  // 40 characters
  EXPECT_EQ(p.model_id.view(), "01234567890123456789012345678901");
  N2kPayload payload = to_payload(p);
  EXPECT_EQ(decode_product_information(payload.view())->model_id, p.model_id);
  // Other senders pad with NUL, spaces or '@' (canboat strips them all) and may end at a NUL.
  for (std::size_t i = 0; i < 32; ++i)
    payload.bytes[4 + 32 + i] = i < 3 ? static_cast<std::uint8_t>('v') : std::uint8_t{' '};
  payload.bytes[4 + 64] = 'x';
  payload.bytes[4 + 65] = 0;
  payload.bytes[4 + 66] = 'y';
  for (std::size_t i = 0; i < 32; ++i)
    payload.bytes[4 + 96 + i] = '@';
  const auto d = decode_product_information(payload.view());
  EXPECT_EQ(d->software_version.view(), "vvv");
  EXPECT_EQ(d->model_version.view(), "x");
  EXPECT_EQ(d->model_serial_code.view(), "");
  EXPECT_FALSE(decode_product_information(payload.view().first(133)));
}

TEST(N2kStandardPgns, PgnListRoundTrip) {
  const std::vector<std::uint32_t> pgns{59392, 59904, 60928, 126464, 126993, 126996, 127250};
  const PgnList l = make_pgn_list(PgnListFunction::transmit, pgns);
  const N2kPayload payload = to_payload(l);
  ASSERT_EQ(payload.size, 1u + 3u * pgns.size());
  EXPECT_EQ(payload.bytes[0], 0);
  EXPECT_EQ(payload.bytes[1], 0x00);  // 59392 = 0x00E800
  EXPECT_EQ(payload.bytes[2], 0xE8);
  EXPECT_EQ(payload.bytes[3], 0x00);

  FastPacketEncoder enc;
  enc.set_next_sequence(PgnList::kPgn, 6);
  const FastPacketFrames frames = encode(l, N2kRoute{.source = 0x23, .destination = 0xF9}, enc);
  EXPECT_EQ(frames.frames[0].can_id, 0x19EEF923u | CAN_EFF_FLAG);  // 126464 is PDU1
  const auto done = reassemble(frames);
  ASSERT_TRUE(done);
  const auto d = decode_pgn_list(*done);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->message, l);
  EXPECT_EQ(d->id.destination, 0xF9);
}

TEST(N2kStandardPgns, PgnListLimits) {
  std::vector<std::uint32_t> many(80, 127250);
  const PgnList l = make_pgn_list(PgnListFunction::receive, many);
  EXPECT_EQ(l.count, PgnList::kMaxEntries);
  EXPECT_EQ(to_payload(l).size, 223u);
  FastPacketEncoder enc;
  EXPECT_EQ(encode(l, kGateway, enc).count, 32u);
  EXPECT_FALSE(decode_pgn_list(std::span<const std::uint8_t>{}));
  const std::uint8_t partial[] = {1, 0x12, 0xF1, 0x01, 0x13};  // a trailing partial entry
  const auto d = decode_pgn_list(partial);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->function, PgnListFunction::receive);
  ASSERT_EQ(d->count, 1u);
  EXPECT_EQ(d->pgns[0], 127250u);
}

TEST(N2kStandardPgns, FastPacketDecodersCheckThePgn) {
  FastPacketEncoder enc;
  const auto done = reassemble(encode(make_pgn_list(PgnListFunction::transmit, {}), kGateway, enc));
  ASSERT_TRUE(done);
  EXPECT_FALSE(decode_product_information(*done));
  EXPECT_TRUE(decode_pgn_list(*done));
}

}  // namespace
