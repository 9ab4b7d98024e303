// FieldPreference: field samples win over interleaved attitude-only ones for 2 s, except after
// the gateway itself switched the device back to attitude output.
#include "gateway/pipeline/field_preference.hpp"

#include <chrono>

#include <gtest/gtest.h>

namespace cgw::gateway {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace field_preference_test {
namespace {

using namespace std::chrono_literals;
using serial::Clock;

constexpr auto kField = SensorOutput::field;
constexpr auto kAttitude = SensorOutput::attitude_only;
const Clock::time_point t0{};

TEST(FieldPreference, InterleavedAttitudeSamplesAreIgnoredWhileFieldSamplesFlow) {
  FieldPreference p;
  EXPECT_TRUE(p.accept(kAttitude, t0)) << "no field seen yet";
  EXPECT_TRUE(p.accept(kField, t0 + 100ms));
  EXPECT_FALSE(p.accept(kAttitude, t0 + 150ms));
  EXPECT_TRUE(p.accept(kField, t0 + 200ms));
  EXPECT_FALSE(p.accept(kAttitude, t0 + 2199ms));
  EXPECT_TRUE(p.accept(kAttitude, t0 + 2200ms)) << "2 s without field: attitude again";
  EXPECT_TRUE(p.accept(SensorOutput::unknown, t0 + 2300ms));
}

TEST(FieldPreference, TheGatewaysSwitchBackToAttitudeEndsTheWindowAtOnce) {
  FieldPreference p;
  for (int i = 0; i < 10; ++i)
    EXPECT_TRUE(p.accept(kField, t0 + i * 100ms));  // *M lines during the calibration
  p.field_output_ending();                          // the gateway wrote *S *H *S
  // The device sends a few more *M lines before the switch takes effect: still used, but
  // they must not hold back the heading lines that follow.
  EXPECT_TRUE(p.accept(kField, t0 + 1000ms));
  EXPECT_TRUE(p.accept(kField, t0 + 1100ms));
  EXPECT_TRUE(p.accept(kAttitude, t0 + 1200ms)) << "no 2 s of not-available heading";
  EXPECT_TRUE(p.accept(kAttitude, t0 + 1300ms));
}

TEST(FieldPreference, AfterTheSwitchTookEffectFieldSamplesWinAgain) {
  FieldPreference p;
  EXPECT_TRUE(p.accept(kField, t0));
  p.field_output_ending();
  EXPECT_TRUE(p.accept(kAttitude, t0 + 100ms));
  // A device that sends field again (e.g. a later session's *M) gets the preference back.
  EXPECT_TRUE(p.accept(kField, t0 + 200ms));
  EXPECT_FALSE(p.accept(kAttitude, t0 + 300ms));
}

TEST(FieldPreference, ResetForgetsTheFieldSamplesOfTheLastConnection) {
  FieldPreference p;
  EXPECT_TRUE(p.accept(kField, t0));
  p.reset();
  EXPECT_TRUE(p.accept(kAttitude, t0 + 100ms));
}

}  // namespace
}  // namespace field_preference_test

}  // namespace cgw::gateway
