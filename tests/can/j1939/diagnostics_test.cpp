// DM1/DM2: the J1939-73 layout byte by byte (worked examples), the "no fault" form, one DTC in
// one frame, several through the transport protocol, the lamp bits, the SPN's high bits, what
// the decoder skips and refuses.
#include "can/j1939/diagnostics.hpp"

#include <array>
#include <vector>

#include <gtest/gtest.h>

namespace {

using namespace cgw::can::j1939;

std::vector<std::uint8_t> encoded(const DiagnosticMessage& m) {
  std::vector<std::uint8_t> out(kMaxDmBytes, 0x00);
  out.resize(encode_dm(m, out));
  return out;
}

TEST(J1939Diagnostics, NoDtcIsTheNoFaultForm) {
  // Lamps off; flash byte 0xFF (do not flash); SPN 0, FMI 0, OC 0; padding 0xFF to 8 bytes.
  EXPECT_EQ(encoded(DiagnosticMessage{}),
            (std::vector<std::uint8_t>{0x00, 0xFF, 0x00, 0x00, 0x00, 0x00, 0xFF, 0xFF}));
  const auto d = decode_dm(encoded(DiagnosticMessage{}));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->dtc_count, 0u);
  EXPECT_EQ(d->lamps, LampStatus{});
}

TEST(J1939Diagnostics, WorkedExampleOneDtc) {
  // Amber warning lamp on (bits 3-2 of byte 0 = 01 -> 0x04); SPN 3318 = 0x00CF6: F6 0C, high
  // bits 000 with FMI 2 -> 0x02; CM 0 and OC 5 -> 0x05; 2 padding bytes.
  DiagnosticMessage m;
  m.lamps.amber_warning = Lamp::on;
  ASSERT_TRUE(m.add({.spn = 3318, .fmi = 2, .occurrence_count = 5}));
  EXPECT_EQ(encoded(m),
            (std::vector<std::uint8_t>{0x04, 0xFF, 0xF6, 0x0C, 0x02, 0x05, 0xFF, 0xFF}));
  EXPECT_EQ(dm_length(m), 8u);
  const auto d = decode_dm(encoded(m));
  ASSERT_TRUE(d);
  EXPECT_EQ(*d, m);
}

TEST(J1939Diagnostics, WorkedExampleTwoDtcsHighSpnBits) {
  // SPN 516096 = 0x7E000 (the first proprietary SPN): low 16 bits 00 E0, bits 16-18 = 111 in
  // bits 7-5 of the third byte, with FMI 12 -> 0xEC; OC 1. As python-can-j1939's DTC packing:
  // (spn & 0xFFFF) | (spn & 0x70000) << 5 | fmi << 16 | oc << 24 = 0x01ECE000, little-endian.
  DiagnosticMessage m;
  m.lamps = {
      .mil = Lamp::off, .red_stop = Lamp::on, .amber_warning = Lamp::off, .protect = Lamp::on};
  m.add({.spn = 3318, .fmi = 2, .occurrence_count = 5});
  m.add({.spn = 516096, .fmi = 12, .occurrence_count = 1});
  const std::vector<std::uint8_t> expected{0x11, 0xFF, 0xF6, 0x0C, 0x02,
                                           0x05, 0x00, 0xE0, 0xEC, 0x01};
  EXPECT_EQ(encoded(m), expected);  // 10 bytes: through the transport protocol (BAM)
  const std::uint32_t dtc = (516096u & 0xFFFFu) | (516096u & 0x70000u) << 5 | 12u << 16 | 1u << 24;
  EXPECT_EQ(dtc, 0x01ECE000u);
  const auto d = decode_dm(expected);
  ASSERT_TRUE(d);
  EXPECT_EQ(*d, m);
}

TEST(J1939Diagnostics, FortyDtcsTakeTwoPlusFourEachBytes) {
  DiagnosticMessage m;
  m.lamps.mil = Lamp::on;
  for (std::uint32_t i = 0; i < 40; ++i) {
    ASSERT_TRUE(m.add({.spn = 1000 + i * 12345,
                       .fmi = static_cast<std::uint8_t>(i % 32),
                       .occurrence_count = static_cast<std::uint8_t>(i * 3)}));
  }
  EXPECT_EQ(dm_length(m), 2u + 4u * 40u);
  const std::vector<std::uint8_t> bytes = encoded(m);
  ASSERT_EQ(bytes.size(), 162u);
  EXPECT_EQ(bytes[0], 0x40);  // MIL on: bits 7-6 = 01
  const auto d = decode_dm(bytes);
  ASSERT_TRUE(d);
  EXPECT_EQ(*d, m);
  EXPECT_EQ(d->active()[39].spn, 1000u + 39u * 12345u);
}

TEST(J1939Diagnostics, LampBitsAndNotAvailable) {
  const Lamp values[] = {Lamp::off, Lamp::on, Lamp::not_available};
  for (const Lamp a : values) {
    for (const Lamp b : values) {
      DiagnosticMessage m;
      m.lamps = {.mil = a, .red_stop = b, .amber_warning = a, .protect = b};
      const auto d = decode_dm(encoded(m));
      ASSERT_TRUE(d);
      EXPECT_EQ(d->lamps, m.lamps);
    }
  }
  DiagnosticMessage all;
  all.lamps = {Lamp::not_available, Lamp::not_available, Lamp::not_available, Lamp::not_available};
  EXPECT_EQ(encoded(all)[0], 0xFF);
}

TEST(J1939Diagnostics, FieldsAreMaskedAndTheCountSaturates) {
  DiagnosticMessage m;
  m.add({.spn = kMaxSpn - 1, .fmi = 31, .occurrence_count = 200});
  const auto bytes = encoded(m);
  EXPECT_EQ(bytes[2], 0xFE);
  EXPECT_EQ(bytes[3], 0xFF);
  EXPECT_EQ(bytes[4], 0xFF);                 // SPN high bits 111, FMI 11111
  EXPECT_EQ(bytes[5], kMaxOccurrenceCount);  // saturated, conversion method 0
  DiagnosticMessage na;
  na.add({.spn = 100, .fmi = 40, .occurrence_count = kOccurrenceCountNotAvailable});
  const auto nb = encoded(na);
  EXPECT_EQ(nb[4], 40 & 0x1F);
  EXPECT_EQ(nb[5], 0x7F);
  EXPECT_EQ(decode_dm(nb)->active()[0].occurrence_count, kOccurrenceCountNotAvailable);
}

TEST(J1939Diagnostics, TheOutputMustHoldTheMessage) {
  DiagnosticMessage m;
  std::array<std::uint8_t, 7> small{};
  EXPECT_EQ(encode_dm(m, small), 0u);
  m.add({.spn = 1, .fmi = 1});
  m.add({.spn = 2, .fmi = 1});
  std::array<std::uint8_t, 9> nine{};
  EXPECT_EQ(encode_dm(m, nine), 0u);
  std::array<std::uint8_t, 10> ten{};
  EXPECT_EQ(encode_dm(m, ten), 10u);
}

TEST(J1939Diagnostics, TheMessageHoldsWhatTheTransportCanCarry) {
  DiagnosticMessage m;
  for (std::size_t i = 0; i < kMaxDtcs; ++i)
    ASSERT_TRUE(m.add({.spn = 1}));
  EXPECT_FALSE(m.add({.spn = 2}));
  EXPECT_EQ(dm_length(m), kMaxDmBytes);
  EXPECT_LE(kMaxDmBytes, kMaxJ1939Data);
}

TEST(J1939Diagnostics, DecoderSkipsNoFaultAndRefusesWhatItCannotRead) {
  // SPN 0 and SPN 524287 (all ones) are not faults.
  const std::vector<std::uint8_t> padded{0x00, 0xFF, 0xF6, 0x0C, 0x02, 0x05, 0x00,
                                         0x00, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF};
  const auto d = decode_dm(padded);
  ASSERT_TRUE(d);
  ASSERT_EQ(d->dtc_count, 1u);
  EXPECT_EQ(d->active()[0].spn, 3318u);
  // Conversion method 1: an obsolete SPN layout.
  EXPECT_FALSE(
      decode_dm(std::vector<std::uint8_t>{0x00, 0xFF, 0xF6, 0x0C, 0x02, 0x85, 0xFF, 0xFF}));
  // Lengths: 8 or 2 + 4 n.
  for (const std::size_t len : {0u, 2u, 6u, 7u, 9u, 11u, 13u}) {
    EXPECT_FALSE(decode_dm(std::vector<std::uint8_t>(len, 0x00))) << len;
  }
  EXPECT_FALSE(decode_dm(std::vector<std::uint8_t>(kMaxDmBytes + 4, 0x00)));
  EXPECT_TRUE(decode_dm(std::vector<std::uint8_t>(kMaxDmBytes, 0x00)));
}

}  // namespace
