// The 64-bit NAME: the research example decoded by canboatjs (golden), field positions one by
// one, round trips of random values, truncation, validation, and the stable identity number.
#include "can/netmgmt/iso_name.hpp"

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace cgw::can::netmgmt {
namespace {

// 18EEFF23#3930C0FF008C78C0, decoded by canboatjs: unique 12345, manufacturer 2046, function
// 140, class 60 Navigation, industry 4 Marine, AAC 1 (research doc §1.3).
constexpr std::array<std::uint8_t, 8> kGoldenBytes{0x39, 0x30, 0xC0, 0xFF, 0x00, 0x8C, 0x78, 0xC0};
constexpr std::uint64_t kGolden = 0xC0788C00FFC03039u;

IsoName golden_name() {
  IsoName n;
  n.identity_number = 12345;
  n.manufacturer_code = 2046;
  n.function = 140;
  n.vehicle_system = 60;
  n.industry_group = industry_group::kMarine;
  n.arbitrary_address_capable = true;
  return n;
}

TEST(netmgmt_IsoName, GoldenExampleFromTheResearchDoc) {
  EXPECT_EQ(name_from_bytes(kGoldenBytes), kGolden);
  EXPECT_EQ(to_bytes(kGolden), kGoldenBytes);
  const IsoName n = unpack(kGolden);
  EXPECT_EQ(n.identity_number, 12345u);
  EXPECT_EQ(n.manufacturer_code, 2046u);
  EXPECT_EQ(n.ecu_instance, 0u);
  EXPECT_EQ(n.function_instance, 0u);
  EXPECT_EQ(n.function, 140u);
  EXPECT_FALSE(n.reserved);
  EXPECT_EQ(n.vehicle_system, 60u);
  EXPECT_EQ(n.vehicle_system_instance, 0u);
  EXPECT_EQ(n.industry_group, 4u);
  EXPECT_TRUE(n.arbitrary_address_capable);
  EXPECT_EQ(n, golden_name());
  EXPECT_EQ(pack(golden_name()), kGolden);
  EXPECT_TRUE(arbitrary_address_capable(kGolden));
  static_assert(pack(unpack(kGolden)) == kGolden);
}

TEST(netmgmt_IsoName, EachFieldAtItsBits) {
  auto only = [](auto set) {
    IsoName n;
    set(n);
    return pack(n);
  };
  EXPECT_EQ(only([](IsoName& n) { n.identity_number = 0x1FFFFF; }), 0x1FFFFFu);
  EXPECT_EQ(only([](IsoName& n) { n.manufacturer_code = 0x7FF; }), 0x7FFull << 21);
  EXPECT_EQ(only([](IsoName& n) { n.ecu_instance = 7; }), 7ull << 32);
  EXPECT_EQ(only([](IsoName& n) { n.function_instance = 0x1F; }), 0x1Full << 35);
  EXPECT_EQ(only([](IsoName& n) { n.function = 0xFF; }), 0xFFull << 40);
  EXPECT_EQ(only([](IsoName& n) { n.reserved = true; }), 1ull << 48);
  EXPECT_EQ(only([](IsoName& n) { n.vehicle_system = 0x7F; }), 0x7Full << 49);
  EXPECT_EQ(only([](IsoName& n) { n.vehicle_system_instance = 0xF; }), 0xFull << 56);
  EXPECT_EQ(only([](IsoName& n) { n.industry_group = 7; }), 7ull << 60);
  EXPECT_EQ(only([](IsoName& n) { n.arbitrary_address_capable = true; }), 1ull << 63);
}

TEST(netmgmt_IsoName, RoundTripOfRandomValues) {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 10000; ++i) {
    const std::uint64_t v = rng();
    const IsoName n = unpack(v);
    ASSERT_EQ(pack(n), v) << std::hex << v;
    ASSERT_FALSE(first_invalid_field(n)) << std::hex << v;
    ASSERT_EQ(unpack(pack(n)), n);
    ASSERT_EQ(name_from_bytes(to_bytes(v)), v);
  }
}

TEST(netmgmt_IsoName, OutOfRangeFieldsAreNamedAndTruncatedByPack) {
  IsoName n = golden_name();
  EXPECT_EQ(first_invalid_field(n), std::nullopt);
  n.manufacturer_code = 2048;
  EXPECT_EQ(first_invalid_field(n), "manufacturer_code");
  EXPECT_EQ(unpack(pack(n)).manufacturer_code, 0u);  // 2048 & 0x7FF
  n.identity_number = 1u << 21;                      // the first field is reported first
  EXPECT_EQ(first_invalid_field(n), "identity_number");

  auto invalid = [](auto set) {
    IsoName m;
    set(m);
    return first_invalid_field(m);
  };
  EXPECT_EQ(invalid([](IsoName& m) { m.ecu_instance = 8; }), "ecu_instance");
  EXPECT_EQ(invalid([](IsoName& m) { m.function_instance = 32; }), "function_instance");
  EXPECT_EQ(invalid([](IsoName& m) { m.vehicle_system = 128; }), "vehicle_system");
  EXPECT_EQ(invalid([](IsoName& m) { m.vehicle_system_instance = 16; }), "vehicle_system_instance");
  EXPECT_EQ(invalid([](IsoName& m) { m.industry_group = 8; }), "industry_group");
  EXPECT_EQ(invalid([](IsoName& m) { m.function = 255; }), std::nullopt);
}

TEST(netmgmt_IsoName, LowerNameMeansHigherPriority) {
  // The comparison a contest makes is on the packed value: the identity number decides only
  // between NAMEs equal in every higher field.
  IsoName a = golden_name();
  IsoName b = golden_name();
  b.identity_number = a.identity_number + 1;
  EXPECT_LT(pack(a), pack(b));
  b = golden_name();
  b.arbitrary_address_capable = false;  // bit 63 dominates
  EXPECT_LT(pack(b), pack(a));
}

TEST(netmgmt_IsoName, IdentityNumberFromStableTextIsFnv1aFoldedTo21Bits) {
  static_assert(fnv1a32("") == 0x811C9DC5u);
  static_assert(fnv1a32("a") == 0xE40C292Cu);
  EXPECT_EQ(identity_number_from(""), 0x1C99CDu);  // (h >> 21) ^ (h & 0x1FFFFF)
  EXPECT_EQ(identity_number_from("a"), 0xC2E0Cu);
  EXPECT_EQ(identity_number_from("/dev/ttyUSB0"), 0x1C20CDu);
  EXPECT_EQ(identity_number_from("0123456789abcdef0123456789abcdef\n"), 0x104983u);
  EXPECT_EQ(identity_number_from("  /dev/ttyUSB0\r\n"), identity_number_from("/dev/ttyUSB0"));
  EXPECT_EQ(identity_number_from(" \n"), identity_number_from(""));
  EXPECT_NE(identity_number_from("/dev/ttyUSB0"), identity_number_from("/dev/ttyUSB1"));
  std::mt19937 rng(7);
  for (int i = 0; i < 1000; ++i) {
    std::string s(static_cast<std::size_t>(rng() % 40), ' ');
    for (auto& c : s)
      c = static_cast<char>(rng() % 256);
    ASSERT_LE(identity_number_from(s), kIdentityNumberMask);
  }
}

}  // namespace
}  // namespace cgw::can::netmgmt
