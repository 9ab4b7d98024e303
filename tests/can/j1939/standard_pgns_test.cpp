// 65256 Vehicle Direction/Speed and 61459 Slope Sensor Information: golden payloads, round trips
// within half a resolution step, limits, wrapping of the bearing, not-available, error and
// reserved values, payload lengths.
#include "can/j1939/standard_pgns.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace {

using namespace cgw::can::j1939;
using Bytes = std::array<std::uint8_t, 8>;

constexpr double kBearingStep = 1.0 / 128;
constexpr double kSsiStep = 0.002;

TEST(J1939Vds, GoldenBearingNinetyDegrees) {
  // 90 deg / (1/128 deg) = 11520 = 0x2D00, little-endian 00 2D; the rest not available.
  EXPECT_EQ(encode(VehicleDirectionSpeed{.compass_bearing_deg = 90.0}),
            (Bytes{0x00, 0x2D, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
}

TEST(J1939Vds, GoldenBearingAndPitch) {
  // Pitch -4.32 deg: (-4.32 + 200) * 128 = 25047.04 -> 25047 = 0x61D7.
  const Bytes p = encode(VehicleDirectionSpeed{.compass_bearing_deg = 90.0, .pitch_deg = -4.32});
  EXPECT_EQ(p, (Bytes{0x00, 0x2D, 0xFF, 0xFF, 0xD7, 0x61, 0xFF, 0xFF}));
  const auto d = decode_vehicle_direction_speed(p);
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(*d->compass_bearing_deg, 90.0);
  EXPECT_NEAR(*d->pitch_deg, -4.32, kBearingStep / 2);
}

TEST(J1939Vds, RoundTripsWithinHalfAStep) {
  for (double b = 0.0; b < 360.0; b += 7.3) {
    for (double pitch = -90.0; pitch <= 90.0; pitch += 11.1) {
      const auto d = decode_vehicle_direction_speed(
          encode(VehicleDirectionSpeed{.compass_bearing_deg = b, .pitch_deg = pitch}));
      ASSERT_TRUE(d);
      EXPECT_NEAR(*d->compass_bearing_deg, b, kBearingStep / 2 + 1e-12);
      EXPECT_NEAR(*d->pitch_deg, pitch, kBearingStep / 2 + 1e-12);
    }
  }
}

TEST(J1939Vds, BearingIsReducedToZeroToThreeSixty) {
  const auto bearing = [](double deg) {
    return decode_vehicle_direction_speed(encode(VehicleDirectionSpeed{.compass_bearing_deg = deg}))
        ->compass_bearing_deg.value();
  };
  EXPECT_DOUBLE_EQ(bearing(450.0), 90.0);
  EXPECT_DOUBLE_EQ(bearing(-90.0), 270.0);
  EXPECT_DOUBLE_EQ(bearing(720.0), 0.0);
  EXPECT_DOUBLE_EQ(bearing(359.999), 0.0);  // rounds to 360: sent as 0, not as 360
  EXPECT_DOUBLE_EQ(bearing(359.99), 46079.0 / 128);
  EXPECT_DOUBLE_EQ(bearing(1e9), std::fmod(1e9, 360.0));
}

TEST(J1939Vds, NotAvailableAndOutOfRange) {
  const Bytes na{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(encode(VehicleDirectionSpeed{}), na);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode(VehicleDirectionSpeed{.compass_bearing_deg = nan, .pitch_deg = inf}), na);
  EXPECT_EQ(encode(VehicleDirectionSpeed{.pitch_deg = 302.0}), na);
  EXPECT_EQ(encode(VehicleDirectionSpeed{.pitch_deg = -200.01}), na);
  // The pitch limits themselves: raw 0 and 0xFAFF.
  EXPECT_EQ(encode(VehicleDirectionSpeed{.pitch_deg = -200.0})[4], 0x00);
  const Bytes max = encode(VehicleDirectionSpeed{.pitch_deg = 301.9921875});
  EXPECT_EQ(max[4], 0xFF);
  EXPECT_EQ(max[5], 0xFA);
  const auto d = decode_vehicle_direction_speed(na);
  ASSERT_TRUE(d);
  EXPECT_EQ(*d, VehicleDirectionSpeed{});
}

TEST(J1939Vds, ErrorReservedAndNotAvailableRangesDecodeAsNoValue) {
  for (const unsigned raw : {0xFB00u, 0xFDFFu, 0xFE00u, 0xFE42u, 0xFF00u, 0xFF7Fu}) {
    const Bytes p{static_cast<std::uint8_t>(raw), static_cast<std::uint8_t>(raw >> 8), 0xFF, 0xFF,
                  static_cast<std::uint8_t>(raw), static_cast<std::uint8_t>(raw >> 8), 0xFF, 0xFF};
    const auto d = decode_vehicle_direction_speed(p);
    ASSERT_TRUE(d);
    EXPECT_FALSE(d->compass_bearing_deg) << raw;
    EXPECT_FALSE(d->pitch_deg) << raw;
  }
  // The largest valid value is a value (501.99 deg: another sender's full range).
  const auto top = decode_vehicle_direction_speed(Bytes{0xFF, 0xFA, 0, 0, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(*top->compass_bearing_deg, 64255.0 / 128);
}

TEST(J1939Vds, PayloadLengths) {
  const std::vector<std::uint8_t> shorter{0x00, 0x2D, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_FALSE(decode_vehicle_direction_speed(shorter));
  const std::vector<std::uint8_t> longer{0x00, 0x2D, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x12};
  const auto d = decode_vehicle_direction_speed(longer);
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(*d->compass_bearing_deg, 90.0);
}

TEST(J1939Ssi, GoldenPayload) {
  // Pitch -4.32: (-4.32 + 64) / 0.002 = 29840 = 0x7490; roll 12.346: 38173 = 0x951D; pitch rate
  // not available; byte 6: pitch FoM 0, roll FoM 0 << 2, rate FoM 3 << 4, compensated 1 << 6 =
  // 0x70; latency 25 ms / 0.5 = 50 = 0x32.
  const SlopeSensorInformation m{.pitch_deg = -4.32,
                                 .roll_deg = 12.346,
                                 .pitch_fom = FigureOfMerit::fully_functional,
                                 .roll_fom = FigureOfMerit::fully_functional,
                                 .pitch_rate_fom = FigureOfMerit::not_available,
                                 .compensated = true,
                                 .latency_ms = 25.0};
  const Bytes p = encode(m);
  EXPECT_EQ(p, (Bytes{0x90, 0x74, 0x1D, 0x95, 0xFF, 0xFF, 0x70, 0x32}));
  const auto d = decode_slope_sensor_information(p);
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d->pitch_deg, -4.32, kSsiStep / 2);
  EXPECT_NEAR(*d->roll_deg, 12.346, kSsiStep / 2);
  EXPECT_FALSE(d->pitch_rate_deg_s);
  EXPECT_EQ(d->pitch_fom, FigureOfMerit::fully_functional);
  EXPECT_EQ(d->roll_fom, FigureOfMerit::fully_functional);
  EXPECT_EQ(d->pitch_rate_fom, FigureOfMerit::not_available);
  EXPECT_EQ(d->compensated, true);
  EXPECT_DOUBLE_EQ(*d->latency_ms, 25.0);
}

TEST(J1939Ssi, RoundTripsEveryFieldCombination) {
  const FigureOfMerit foms[] = {FigureOfMerit::fully_functional, FigureOfMerit::degraded,
                                FigureOfMerit::error, FigureOfMerit::not_available};
  const std::optional<bool> states[] = {std::nullopt, false, true};
  for (const FigureOfMerit a : foms) {
    for (const FigureOfMerit b : foms) {
      for (const std::optional<bool> c : states) {
        const SlopeSensorInformation m{.pitch_deg = 1.234,
                                       .roll_deg = -63.5,
                                       .pitch_rate_deg_s = 2.5,
                                       .pitch_fom = a,
                                       .roll_fom = b,
                                       .pitch_rate_fom = a,
                                       .compensated = c,
                                       .latency_ms = 125.0};
        const auto d = decode_slope_sensor_information(encode(m));
        ASSERT_TRUE(d);
        EXPECT_EQ(d->pitch_fom, a);
        EXPECT_EQ(d->roll_fom, b);
        EXPECT_EQ(d->pitch_rate_fom, a);
        EXPECT_EQ(d->compensated, c);
        EXPECT_NEAR(*d->pitch_deg, 1.234, kSsiStep / 2);
        EXPECT_NEAR(*d->roll_deg, -63.5, kSsiStep / 2);
        EXPECT_NEAR(*d->pitch_rate_deg_s, 2.5, kSsiStep / 2);
        EXPECT_DOUBLE_EQ(*d->latency_ms, 125.0);
      }
    }
  }
}

TEST(J1939Ssi, LimitsAndOutOfRange) {
  // -64 = raw 0; 64.51 = raw 0xFAFF; beyond: not available (a clamped angle would be a lie).
  const Bytes low = encode(SlopeSensorInformation{.pitch_deg = -64.0, .roll_deg = 64.51});
  EXPECT_EQ(low[0], 0x00);
  EXPECT_EQ(low[1], 0x00);
  EXPECT_EQ(low[2], 0xFF);
  EXPECT_EQ(low[3], 0xFA);
  const Bytes out = encode(SlopeSensorInformation{
      .pitch_deg = -64.01, .roll_deg = 64.52, .pitch_rate_deg_s = 100.0, .latency_ms = 125.5});
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(encode(SlopeSensorInformation{.latency_ms = -0.5})[7], 0xFF);
  EXPECT_EQ(encode(SlopeSensorInformation{.latency_ms = 0.0})[7], 0x00);
  EXPECT_EQ(encode(SlopeSensorInformation{}),
            (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
}

TEST(J1939Ssi, ErrorAndReservedValuesDecodeAsNoValue) {
  // Angles 0xFE00 (error), 0xFC00 (reserved), 0xFF12 (not available); compensated 2 (error);
  // latency 0xFE (error).
  const Bytes p{0x00, 0xFE, 0x00, 0xFC, 0x12, 0xFF, 0xA4, 0xFE};
  const auto d = decode_slope_sensor_information(p);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->pitch_deg);
  EXPECT_FALSE(d->roll_deg);
  EXPECT_FALSE(d->pitch_rate_deg_s);
  EXPECT_EQ(d->pitch_fom, FigureOfMerit::fully_functional);  // 0xA4: 00 01 10 10
  EXPECT_EQ(d->roll_fom, FigureOfMerit::degraded);
  EXPECT_EQ(d->pitch_rate_fom, FigureOfMerit::error);
  EXPECT_FALSE(d->compensated);
  EXPECT_FALSE(d->latency_ms);
  for (const std::uint8_t latency : {std::uint8_t{0xFB}, std::uint8_t{0xFD}, std::uint8_t{0xFF}}) {
    const Bytes q{0, 0, 0, 0, 0, 0, 0, latency};
    EXPECT_FALSE(decode_slope_sensor_information(q)->latency_ms) << int{latency};
  }
  EXPECT_DOUBLE_EQ(*decode_slope_sensor_information(Bytes{0, 0, 0, 0, 0, 0, 0, 0xFA})->latency_ms,
                   125.0);
  EXPECT_FALSE(decode_slope_sensor_information(std::span<const std::uint8_t>(p.data(), 4)));
}

}  // namespace
