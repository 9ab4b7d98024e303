// The generic codec: every signal of every message round-trips at its limits, at a value in the
// middle and at not-available, alone and together with all other signals; out-of-range rules.
#include "can/signal_codec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "can/message_catalog.hpp"

namespace {

using namespace cgw::can;

constexpr IdScheme kIds = default_scheme(false, 3);

std::string where(const MessageSpec& m, const SignalSpec& s) {
  return std::string(m.name) + "." + std::string(s.name);
}

// A value inside the range that is not a limit and exercises the sign (if any).
double middle(const SignalSpec& s) {
  const RawRange r = valid_raw_range(s);
  const std::int64_t raw = r.min + (r.max - r.min) / 3;
  return s.offset + static_cast<double>(raw) * s.scale;
}

// The pages a message's frames can carry: {-1} without a multiplexor, else every page value.
std::vector<std::int64_t> pages_of(const MessageSpec& m) {
  std::vector<std::int64_t> pages;
  for (const SignalSpec& s : m.signals) {
    if (s.page >= 0 && std::find(pages.begin(), pages.end(), s.page) == pages.end()) {
      pages.push_back(s.page);
    }
  }
  if (pages.empty()) pages.push_back(-1);
  return pages;
}

// The physical value that selects `page` in the multiplexor (its raw step is the page).
std::optional<double> page_value(const SignalSpec& mux, std::int64_t page) {
  return mux.offset + static_cast<double>(page) * mux.scale;
}

TEST(SignalCodec, EverySignalRoundTripsAtLimitsMiddleAndNotAvailable) {
  for (const MessageSpec& m : kMessageCatalog) {
    const std::size_t mux = multiplexor_index(m);
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      const SignalSpec& s = m.signals[i];
      SCOPED_TRACE(where(m, s));
      for (const std::optional<double> v :
           {std::optional<double>(s.minimum), std::optional<double>(s.maximum),
            std::optional<double>(middle(s)), std::optional<double>()}) {
        // The signal alone, everything else not available (in a multiplexed message: on the
        // signal's page, or the first page for the signals of every page) ...
        std::vector<std::optional<double>> phys(m.signals.size());
        std::int64_t page = -1;
        if (mux < m.signals.size() && i != mux) {
          page = s.page >= 0 ? s.page : pages_of(m).front();
          phys[mux] = page_value(m.signals[mux], page);
        }
        phys[i] = v;
        if (i == mux) page = v ? std::llround((*v - s.offset) / s.scale) : s.not_available_raw;
        const can_frame f = encode_physical(m, kIds, phys);
        EXPECT_EQ(f.len, m.dlc);
        const DecodedSignals d = decode_signals(m, f);
        ASSERT_EQ(d.count, m.signals.size());
        for (std::size_t j = 0; j < d.count; ++j) {
          if (j == i || j == mux) continue;
          if (!carried_in(m.signals[j], page)) {
            EXPECT_EQ(d.values[j].status, SignalStatus::absent) << m.signals[j].name;
            continue;
          }
          // A cumulative counter has no not-available value: a missing one is its minimum.
          EXPECT_EQ(d.values[j].status, m.signals[j].has_not_available ? SignalStatus::not_available
                                                                       : SignalStatus::valid)
              << m.signals[j].name;
          EXPECT_EQ(d.values[j].raw, missing_raw(m.signals[j])) << m.signals[j].name;
        }
        if (v) {
          ASSERT_EQ(d.values[i].status, SignalStatus::valid);
          EXPECT_NEAR(d.values[i].physical, *v, s.scale * 1e-6);
        } else if (s.has_not_available) {
          EXPECT_EQ(d.values[i].status, SignalStatus::not_available);
          EXPECT_EQ(d.values[i].raw, s.not_available_raw);
        } else {
          EXPECT_EQ(d.values[i].status, SignalStatus::valid);
          EXPECT_EQ(d.values[i].raw, valid_raw_range(s).min);
        }
      }
    }
  }
}

TEST(SignalCodec, AllSignalsAtOnceDoNotDisturbEachOther) {
  for (const MessageSpec& m : kMessageCatalog) {
    const std::size_t mux = multiplexor_index(m);
    for (const std::int64_t page : pages_of(m)) {
      for (int which = 0; which < 3; ++which) {
        std::vector<std::optional<double>> phys;
        for (const SignalSpec& s : m.signals) {
          phys.push_back(which == 0 ? s.minimum : which == 1 ? s.maximum : middle(s));
        }
        if (mux < m.signals.size()) phys[mux] = page_value(m.signals[mux], page);
        const DecodedSignals d = decode_signals(m, encode_physical(m, kIds, phys));
        for (std::size_t i = 0; i < d.count; ++i) {
          SCOPED_TRACE(where(m, m.signals[i]));
          if (!carried_in(m.signals[i], page)) {
            EXPECT_EQ(d.values[i].status, SignalStatus::absent);
            continue;
          }
          ASSERT_EQ(d.values[i].status, SignalStatus::valid);
          EXPECT_NEAR(d.values[i].physical, *phys[i], m.signals[i].scale * 1e-6);
        }
      }
    }
  }
}

// A page's frame leaves every other page's bits at 1 (the unused-bits rule), so a decoder that
// ignores the multiplexor reads the other pages' signals as not available, never as numbers.
TEST(SignalCodec, AMultiplexedFrameLeavesOtherPagesBitsAtOne) {
  const MessageSpec& m = message_spec(MessageKind::compass_integrity);
  const std::size_t mux = multiplexor_index(m);
  ASSERT_LT(mux, m.signals.size());
  for (const std::int64_t page : pages_of(m)) {
    std::vector<std::optional<double>> phys;
    for (const SignalSpec& s : m.signals)
      phys.push_back(s.minimum);
    phys[mux] = page_value(m.signals[mux], page);
    const std::uint64_t payload = payload_of(encode_physical(m, kIds, phys));
    std::uint64_t carried = 0;
    for (const SignalSpec& s : m.signals) {
      if (carried_in(s, page)) carried |= ((std::uint64_t{1} << s.length) - 1) << s.start_bit;
    }
    EXPECT_EQ(payload | carried, ~std::uint64_t{0}) << "page " << page;
    EXPECT_EQ(extract_raw(payload, m.signals[mux]), page);
  }
}

TEST(SignalCodec, QuantizesToTheNearestStep) {
  const MessageSpec& hdg = message_spec(MessageKind::compass_heading);
  const SignalSpec& heading = hdg.signals[signal_index(MessageKind::compass_heading, "Heading")];
  EXPECT_EQ(to_raw(heading, 123.454), 12345);
  EXPECT_EQ(to_raw(heading, 123.456), 12346);
  const SignalSpec& pitch = hdg.signals[signal_index(MessageKind::compass_heading, "Pitch")];
  EXPECT_EQ(to_raw(pitch, -12.345), -1235);  // half away from zero
  EXPECT_EQ(to_raw(pitch, -0.004), 0);
}

TEST(SignalCodec, OutOfRangeRules) {
  constexpr MessageKind kHdg = MessageKind::compass_heading;
  const MessageSpec& hdg = message_spec(kHdg);
  const SignalSpec& heading = hdg.signals[signal_index(kHdg, "Heading")];  // wraps modulo 360
  EXPECT_EQ(to_raw(heading, 360.0), 0);
  EXPECT_EQ(to_raw(heading, 359.996), 0);  // rounds to 360.00 = 0.00
  EXPECT_EQ(to_raw(heading, -0.01), 35999);
  EXPECT_EQ(to_raw(heading, 725.5), 550);            // 5.5 deg
  const std::int64_t huge = to_raw(heading, 1e300);  // any finite value wraps into the range
  EXPECT_GE(huge, 0);
  EXPECT_LE(huge, 35999);

  const SignalSpec& pitch = hdg.signals[signal_index(kHdg, "Pitch")];  // -> not available
  EXPECT_EQ(to_raw(pitch, 90.004), 9000);
  EXPECT_EQ(to_raw(pitch, 90.006), pitch.not_available_raw);
  EXPECT_EQ(to_raw(pitch, -1e9), pitch.not_available_raw);
  EXPECT_EQ(to_raw(pitch, std::numeric_limits<double>::quiet_NaN()), pitch.not_available_raw);
  EXPECT_EQ(to_raw(pitch, std::numeric_limits<double>::infinity()), pitch.not_available_raw);

  const SignalSpec& counter = hdg.signals[signal_index(kHdg, "Counter")];  // wraps modulo 255
  EXPECT_EQ(to_raw(counter, 254.0), 254);
  EXPECT_EQ(to_raw(counter, 255.0), 0);
  EXPECT_EQ(to_raw(counter, 256.0), 1);

  constexpr MessageKind kSta = MessageKind::calibration_status;
  const MessageSpec& status = message_spec(kSta);
  const SignalSpec& progress = status.signals[signal_index(kSta, "Progress")];  // saturates
  EXPECT_EQ(to_raw(progress, 100.7), 200);
  EXPECT_EQ(to_raw(progress, -3.0), 0);
  EXPECT_EQ(to_raw(progress, std::nullopt), 255);
  const SignalSpec& samples = status.signals[signal_index(kSta, "Samples")];
  EXPECT_EQ(to_raw(samples, 1e7), 65534);
}

TEST(SignalCodec, RawValuesOutsideTheValidRangeDecodeAsOutOfRangeNotAsNumbers) {
  const SignalSpec& pitch = message_spec(MessageKind::compass_heading)
                                .signals[signal_index(MessageKind::compass_heading, "Pitch")];
  const SignalValue v = interpret(pitch, 10000);  // 100 deg of pitch
  EXPECT_EQ(v.status, SignalStatus::out_of_range);
  EXPECT_FALSE(v.value().has_value());
  EXPECT_EQ(interpret(pitch, -9000).status, SignalStatus::valid);
  EXPECT_EQ(interpret(pitch, 0x3FFF).status, SignalStatus::not_available);
}

TEST(SignalCodec, BitsAreLittleEndianAndSignExtended) {
  SignalSpec s{.name = "X", .start_bit = 4, .length = 12, .is_signed = true};
  std::uint64_t p = insert_raw(0, s, -2);  // 0xFFE << 4
  EXPECT_EQ(p, 0xFFE0u);
  EXPECT_EQ(extract_raw(p, s), -2);
  EXPECT_EQ(extract_raw(insert_raw(~std::uint64_t{0}, s, 5), s), 5);
  EXPECT_EQ(insert_raw(~std::uint64_t{0}, s, 0), ~std::uint64_t{0xFFF0});

  can_frame f{};
  f.len = 8;
  for (int i = 0; i < 8; ++i)
    f.data[i] = static_cast<__u8>(0x10 + i);
  EXPECT_EQ(payload_of(f), 0x1716151413121110u);
  f.len = 2;
  EXPECT_EQ(payload_of(f), 0x1110u);
}

TEST(SignalCodec, UnusedBitsAreSentAsOnes) {
  // CompassField leaves byte 7 unused; GatewayCommand bytes 2 and 3.
  std::vector<std::optional<double>> zeros(4, 0.0);
  const can_frame field = encode_physical(message_spec(MessageKind::compass_field), kIds, zeros);
  EXPECT_EQ(field.data[7], 0xFF);
  EXPECT_EQ(field.data[0], 0x00);
  const can_frame cmd = encode_physical(message_spec(MessageKind::gateway_command), kIds,
                                        std::vector<std::optional<double>>(3, 0.0));
  EXPECT_EQ(cmd.data[2], 0xFF);
  EXPECT_EQ(cmd.data[3], 0xFF);
  EXPECT_EQ(cmd.data[4], 0x00);
}

TEST(SignalCodec, LayoutCheckRejectsRemoteErrorAndShortFrames) {
  const MessageSpec& m = message_spec(MessageKind::compass_heading);
  can_frame f = encode_physical(m, kIds, {});
  EXPECT_TRUE(has_layout_of(m, f));
  f.len = 7;
  EXPECT_FALSE(has_layout_of(m, f));
  f.len = 8;
  f.can_id |= CAN_RTR_FLAG;
  EXPECT_FALSE(has_layout_of(m, f));
  f.can_id = (f.can_id & ~CAN_RTR_FLAG) | CAN_ERR_FLAG;
  EXPECT_FALSE(has_layout_of(m, f));
}

// A cumulative counter (has_not_available false) uses every raw value: the top one is a count,
// the value after it wraps to 0, and a missing or non-finite value is the minimum (no stolen
// value for a receiver's modulo difference to trip over).
TEST(SignalCodec, ASignalWithoutANotAvailableValueWrapsThroughEveryRawValue) {
  const SignalSpec s{.name = "Count",
                     .length = 16,
                     .minimum = 0.0,
                     .maximum = 65535.0,
                     .has_not_available = false,
                     .out_of_range = OutOfRange::wrap,
                     .comment = "test"};
  EXPECT_EQ(to_raw(s, 65535.0), 65535);
  EXPECT_EQ(to_raw(s, 65536.0), 0);
  EXPECT_EQ(to_raw(s, 65536.0 * 3 + 7), 7);
  EXPECT_EQ(to_raw(s, std::nullopt), 0);
  EXPECT_EQ(to_raw(s, std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(missing_raw(s), 0);
  EXPECT_EQ(interpret(s, 65535).status, SignalStatus::valid);
  EXPECT_EQ(interpret(s, 0).status, SignalStatus::valid);  // not_available_raw (0) is unused
  EXPECT_DOUBLE_EQ(interpret(s, 65535).physical, 65535.0);
}

}  // namespace
