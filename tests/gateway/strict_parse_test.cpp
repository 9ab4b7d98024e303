#include "gateway/config/strict_parse.hpp"

#include <cstdint>

#include <gtest/gtest.h>

namespace cgw::gateway {
namespace {

TEST(StrictParse, Integers) {
  EXPECT_EQ(parse_integer("0"), 0);
  EXPECT_EQ(parse_integer("-42"), -42);
  EXPECT_EQ(parse_integer("0x500"), 0x500);
  EXPECT_EQ(parse_integer("0X18FF4000"), 0x18FF4000);
  EXPECT_EQ(parse_integer("9223372036854775807"), INT64_MAX);
  for (const char* bad : {"", " 1", "1 ", "+1", "1.0", "1e3", "0x", "0x-1", "-0x10", "12a",
                          "9223372036854775808", "0xG"}) {
    EXPECT_FALSE(parse_integer(bad).has_value()) << bad;
  }
}

TEST(StrictParse, Numbers) {
  EXPECT_EQ(parse_finite_number("12"), 12.0);
  EXPECT_EQ(parse_finite_number("-0.5"), -0.5);
  EXPECT_EQ(parse_finite_number("1e-3"), 1e-3);
  for (const char* bad : {"", "nan", "inf", "-inf", "1e999", "1,5", "+2", "2.5x", " 2", "0x10"}) {
    EXPECT_FALSE(parse_finite_number(bad).has_value()) << bad;
  }
}

TEST(StrictParse, Booleans) {
  for (const char* t : {"true", "yes", "on", "1"})
    EXPECT_EQ(parse_boolean(t), true) << t;
  for (const char* f : {"false", "no", "off", "0"})
    EXPECT_EQ(parse_boolean(f), false) << f;
  for (const char* bad : {"", "TRUE", "y", "2", "enabled"}) {
    EXPECT_FALSE(parse_boolean(bad).has_value()) << bad;
  }
}

}  // namespace
}  // namespace cgw::gateway
