// Issue 12, "no per-line allocation": the path a serial line takes through the gateway — framing,
// parsing, the heading-source lock, compensation with a committed calibration, the integrity
// monitors (issue 15) against that calibration's swing, and each
// profile's on-sample messages into the reused ProfileOutput, with the profile's timer ticks in
// between — allocates nothing once its buffers have grown. It caught the TX schedule returning a
// fresh vector of due messages on every tick (about 3 allocations per 10 ms tick). This executable
// replaces the global operator new to count allocations, which is why it is a test of its own and
// is not built where AddressSanitizer replaces the allocator itself
// (tests/pipeline/CMakeLists.txt).
#include <cstdio>
#include <cstdlib>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gateway/pipeline/integrity_monitor.hpp"
#include "gateway/pipeline/sample_processor.hpp"
#include "gateway/profiles/make_profile.hpp"
#include "gateway/serial/heading_source.hpp"
#include "gateway/serial/line_framer.hpp"
#include "gateway/serial/nmea_checksum.hpp"
#include "gateway/serial/protocol.hpp"

namespace {
// Counted only while a test asks for it; gtest itself allocates between the checks.
bool g_counting = false;
std::size_t g_allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (g_counting) ++g_allocations;
  const auto al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
// Not inlined: inlined into std::allocator, g++ 12 would pair the free() with the new-expression
// and warn of a mismatch (-Wmismatched-new-delete) that replacing both sides makes correct.
[[gnu::noinline]] void operator delete(void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace cgw::gateway {
namespace {

using namespace std::chrono_literals;

// OS5000 lines with heading, tilt, field and accelerometer: every output of every profile.
std::string os5000_block(int first, int lines) {
  std::string block;
  for (int i = first; i < first + lines; ++i) {
    char payload[160];
    std::snprintf(payload, sizeof payload,
                  "C%.1fP2.5R-4.0T28.4Mx%.2fMy%.2fMz173.27Ax0.045Ay-0.065Az0.997", (i % 3600) * 0.1,
                  180.0 + (i % 7), -79.0 - (i % 5));
    block += serial::nmea_frame('$', payload);
    block += "\r\n";
  }
  return block;
}

struct Counted {
  std::size_t samples = 0;
  std::size_t frames = 0;
  std::size_t j1939_messages = 0;
  std::size_t allocations = 0;
  std::uint64_t integrity_samples = 0;  // what the mount monitor took in
};

// Feeds `blocks` reads of 64 lines each, as the reader delivers a 4 KB read, and counts
// allocations from the second block on (the first grows the output buffers).
Counted run(ProfileKind kind, TxMode mode, int blocks) {
  GatewayConfig config;
  config.can.profile = kind;
  config.rates.tx_mode = mode;
  config.rates.compass_heading_hz = 100;
  config.rates.compass_field_hz = 100;
  config.rates.compass_field_raw_hz = 100;
  config.nmea2000.heading_hz = 100;
  config.nmea2000.rate_of_turn_hz = 100;
  config.nmea2000.field_hz = 100;
  config.j1939.vds_hz = 100;
  config.j1939.ssi_hz = 100;
  const serial::Clock::time_point t0{100s};
  auto profile =
      profiles::make_profile(config, {.kept_address = {}, .stable_identity = "test"}, t0);
  serial::ParserConfig parser;
  parser.protocol = serial::Protocol::os5000;
  serial::HeadingSourceLock lock;
  serial::LineFramer framer;
  SampleProcessor processor(HeadingSettings{});
  calib::InPlaneIron iron;
  iron.hard_iron_body_xy = {3.0, -2.0};
  iron.semi_major = 50.0;
  iron.semi_minor = 48.0;
  processor.set_calibration(calib::CommittedCalibration{{0.01, -0.02}, iron, true, false},
                            CompensationMethod::exact);
  IntegrityMonitor integrity;
  calib::CalibrationReference swing;
  swing.misalignment = {0.01, -0.02};
  swing.radius = 196.0;
  swing.plane_offset = 173.0;
  swing.noise_sigma = 0.3;
  integrity.set_reference(swing);

  std::vector<std::string> reads;
  for (int b = 0; b < blocks; ++b)
    reads.push_back(os5000_block(b * 64, 64));
  profiles::ProfileOutput out;
  Counted c;
  std::optional<CarrierOutputs> latest;
  profiles::GatewaySnapshot g;
  g.latest = &latest;
  // Timers, as the wiring's one TX timer would run them: address claims settle, the schedule
  // and the liveness frames go out. Counted as well: they run between the lines.
  auto tick_until = [&](serial::Clock::time_point now) {
    while (profile->next_wakeup() <= now) {
      out.clear();
      profile->on_tick(g, profile->next_wakeup(), out);
      if (g_counting) {
        c.frames += out.frames.size();
        c.j1939_messages += out.j1939_messages.size();
      }
    }
  };
  out.clear();
  profile->start(t0, out);
  auto t = t0 + 1s;  // the address claimed by then (250 ms without a contender)
  tick_until(t);
  for (int b = 0; b < blocks; ++b) {
    if (b == 1) {
      g_allocations = 0;
      g_counting = true;
    }
    const std::string& bytes = reads[static_cast<std::size_t>(b)];
    framer.feed(
        std::span<const char>(bytes.data(), bytes.size()),
        [&](std::string_view line) {
          t += 10ms;
          const serial::ParseResult r = serial::parse_line(parser, line, t);
          const auto* s = std::get_if<serial::CompassSample>(&r);
          if (!s || !lock.admit(*s).use) return;
          tick_until(t);
          const CarrierOutputs o = processor.process(*s);
          integrity.on_sample(*s);
          latest = o;
          out.clear();
          profile->on_sample(o, o.sample_time, out);
          if (g_counting) {
            ++c.samples;
            c.frames += out.frames.size();
            c.j1939_messages += out.j1939_messages.size();
          }
        },
        [] {});
  }
  g_counting = false;
  c.allocations = g_allocations;
  c.integrity_samples = integrity.report().mount.counters.samples;
  return c;
}

TEST(PerLineAllocation, TheCountingAllocatorSeesAnAllocation) {
  std::vector<int> v;
  g_allocations = 0;
  g_counting = true;
  v.resize(static_cast<std::size_t>(g_allocations) + 100);
  g_counting = false;
  EXPECT_EQ(g_allocations, 1u);
  EXPECT_EQ(v.size(), 100u);
}

TEST(PerLineAllocation, NativeOnSampleAllocatesNothingPerLine) {
  const Counted c = run(ProfileKind::native, TxMode::on_sample, 8);
  EXPECT_EQ(c.samples, 7u * 64u);
  EXPECT_EQ(c.integrity_samples, 8u * 64u) << "every line went through the integrity monitors";
  EXPECT_GE(c.frames, c.samples) << "each line put at least its CompassHeading on the bus";
  EXPECT_EQ(c.allocations, 0u);
}

TEST(PerLineAllocation, Nmea2000OnSampleAllocatesNothingPerLine) {
  const Counted c = run(ProfileKind::nmea2000, TxMode::on_sample, 8);
  EXPECT_EQ(c.samples, 7u * 64u);
  EXPECT_GE(c.frames, c.samples);
  EXPECT_EQ(c.allocations, 0u);
}

TEST(PerLineAllocation, J1939OnSampleAllocatesNothingPerLine) {
  const Counted c = run(ProfileKind::j1939, TxMode::on_sample, 8);
  EXPECT_EQ(c.samples, 7u * 64u);
  EXPECT_GE(c.j1939_messages, c.samples);
  EXPECT_EQ(c.allocations, 0u);
}

TEST(PerLineAllocation, TheScheduleModeAllocatesNothingPerLineEither) {
  for (auto kind : {ProfileKind::native, ProfileKind::nmea2000, ProfileKind::j1939}) {
    const Counted c = run(kind, TxMode::schedule, 8);
    EXPECT_EQ(c.samples, 7u * 64u);
    EXPECT_EQ(c.allocations, 0u) << "profile " << static_cast<int>(kind);
  }
}

}  // namespace
}  // namespace cgw::gateway
