// The Asio serial reader against real pseudo-terminals on the host: a valid stream, garbage
// interleaved with valid lines, an over-long line, the device disappearing and coming back
// (reconnect time measured and printed), no_data, the init sequence and commands.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "gateway/serial/serial_reader.hpp"
#include "tests/serial/log_lines.hpp"
#include "tests/serial/reader_harness.hpp"
#include "tests/serial/test_pty.hpp"

namespace cgw::serial::test {
namespace {

using namespace std::chrono_literals;

std::string hmr_line(int i) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%d.%d, 1.5, -2.5\r\n", i % 360, i % 10);
  return buf;
}

class ReaderPty : public ::testing::Test {
 public:
  ReaderConfig config() {
    ReaderConfig c;
    c.device_path = link;
    c.parser.protocol = Protocol::hmr3300;
    return c;
  }
  TempDir dir;
  std::string link = dir.path() + "/compass";
};

TEST_F(ReaderPty, ValidStreamIsDeliveredInOrder) {
  TestPty pty(link);
  ReaderHarness h(config());
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  std::string all;
  for (int i = 0; i < 200; ++i)
    all += hmr_line(i);
  pty.write(all);
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= 200; })) << h.sample_count();
  const auto s = h.samples();
  ASSERT_EQ(s.size(), 200u);
  for (int i = 0; i < 200; ++i) {
    ASSERT_TRUE(s[static_cast<std::size_t>(i)].heading_sensor_deg);
    EXPECT_NEAR(*s[static_cast<std::size_t>(i)].heading_sensor_deg, (i % 360) + (i % 10) / 10.0,
                1e-9);
    EXPECT_EQ(s[static_cast<std::size_t>(i)].pitch_sensor_deg, 1.5);
  }
  for (std::size_t i = 1; i < s.size(); ++i)
    EXPECT_LE(s[i - 1].arrival, s[i].arrival);
  const ReaderCounters c = h.reader().counters();
  EXPECT_EQ(c.lines_accepted, 200u);
  EXPECT_EQ(c.rejected_total(), 0u);
  EXPECT_EQ(c.bytes_received, all.size());
  EXPECT_EQ(c.connects, 1u);
  EXPECT_EQ(h.reader().state(), LinkState::connected);
}

TEST_F(ReaderPty, ValidLinesSurviveInterleavedGarbage) {
  TestPty pty(link);
  ReaderHarness h(config());
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  // Garbage of bytes that can never form a valid line (no digits, commas or dots), sometimes with
  // its own line ends, sometimes prefixed to nothing, sometimes long.
  std::uint32_t x = 12345;
  const auto rnd = [&] { return x = x * 1664525u + 1013904223u; };
  std::size_t garbage_lines = 0;
  for (int i = 0; i < 100; ++i) {
    pty.write(hmr_line(i));
    std::string g;
    const std::size_t n = 1 + rnd() % 40;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t r = rnd() % 4;
      g.push_back(r == 0   ? '\0'
                  : r == 1 ? static_cast<char>(0x80 + rnd() % 0x80)
                  : r == 2 ? 'G'
                           : '$');
    }
    if (i % 10 == 3) g += std::string(600, 'Z');  // over the cap too
    pty.write(g + "\r\n");
    ++garbage_lines;
  }
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= 100; }));
  std::this_thread::sleep_for(100ms);
  const auto s = h.samples();
  ASSERT_EQ(s.size(), 100u);
  for (int i = 0; i < 100; ++i) {
    EXPECT_NEAR(*s[static_cast<std::size_t>(i)].heading_sensor_deg, (i % 360) + (i % 10) / 10.0,
                1e-9);
  }
  const ReaderCounters c = h.reader().counters();
  EXPECT_EQ(c.lines_accepted, 100u);
  EXPECT_EQ(c.rejected_total(), garbage_lines);
  EXPECT_EQ(c.rejected_for(RejectReason::too_long), 10u);
  std::printf(
      "garbage: %zu valid lines delivered, %llu garbage lines rejected (%llu too long, "
      "%llu non-printable, %llu not a number)\n",
      s.size(), static_cast<unsigned long long>(c.rejected_total()),
      static_cast<unsigned long long>(c.rejected_for(RejectReason::too_long)),
      static_cast<unsigned long long>(c.rejected_for(RejectReason::non_printable)),
      static_cast<unsigned long long>(c.rejected_for(RejectReason::not_a_number)));
}

TEST_F(ReaderPty, OverlongLineIsDroppedAndTheNextLineArrives) {
  TestPty pty(link);
  ReaderHarness h(config());
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  pty.write(hmr_line(1));
  const std::string big(10 * 1024, '7');
  for (std::size_t k = 0; k < 10; ++k)
    pty.write(std::string_view(big).substr(k * 1024, 1024));
  pty.write("\r\n" + hmr_line(2));
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= 2; }));
  std::this_thread::sleep_for(50ms);
  const auto s = h.samples();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(*s[1].heading_sensor_deg, 2.2, 1e-9);
  const ReaderCounters c = h.reader().counters();
  EXPECT_EQ(c.rejected_for(RejectReason::too_long), 1u);
  EXPECT_EQ(c.rejected_total(), 1u);
}

// The device disappears (master closed, link removed) and comes back at the same path after
// `away`. Measures how long after its return the reader reports `connected` again.
void disconnect_and_return(ReaderPty& t, ReaderConfig c, std::chrono::milliseconds away,
                           double limit_ms, const char* label) {
  c.init_sequence = {"*S", "*M", "*S"};
  c.init_command_gap = 10ms;
  auto pty = std::make_unique<TestPty>(t.link);
  ReaderHarness h(c);
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  EXPECT_EQ(pty->read_for(300ms), "*S\r\n*M\r\n*S\r\n");
  pty->write(hmr_line(1));
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= 1; }));

  const auto gone = SteadyClock::now();
  pty->close();
  const auto lost = h.wait_state(LinkState::disconnected);
  ASSERT_TRUE(lost) << "no disconnected report";
  std::this_thread::sleep_for(away);

  pty = std::make_unique<TestPty>(t.link);  // link in place: the device is back
  const auto back = SteadyClock::now();
  const auto reconnected = h.wait_state(LinkState::connected, 2, 5000ms);
  ASSERT_TRUE(reconnected) << "never reconnected";
  const double ms = ms_between(back, *reconnected);
  std::printf(
      "%s: disconnect noticed after %.1f ms; device back after %.0f ms; reconnected "
      "%.1f ms after its return (limit %.0f ms)\n",
      label, ms_between(gone, *lost), ms_between(gone, back), ms, limit_ms);
  EXPECT_LT(ms, limit_ms);

  EXPECT_EQ(pty->read_for(300ms), "*S\r\n*M\r\n*S\r\n") << "init sequence after the reconnect";
  pty->write(hmr_line(2));
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= 2; }));
  const ReaderCounters counters = h.reader().counters();
  EXPECT_EQ(counters.reconnects, 1u);
  EXPECT_EQ(counters.disconnects, 1u);
  EXPECT_GE(counters.open_failures, 1u);
  EXPECT_EQ(counters.commands_written, 6u);
  const auto states = h.states();
  ASSERT_GE(states.size(), 3u);
  EXPECT_EQ(states[0].state, LinkState::connected);
  EXPECT_EQ(states[1].state, LinkState::disconnected);
  EXPECT_EQ(states[2].state, LinkState::connected);
}

// Requirement: within 1 s of the device's return. After 1.7 s away the backoff has grown to
// 1.6 s (attempts at 0.1, 0.3, 0.7, 1.5, 3.1 s), so only the inotify hint can meet it.
TEST_F(ReaderPty, ReconnectsWithinOneSecondOfTheDevicesReturn) {
  disconnect_and_return(*this, config(), 1700ms, 1000.0, "reconnect (inotify hint + backoff)");
}

TEST_F(ReaderPty, ReconnectsByBackoffAloneWithinTheBackoffCap) {
  ReaderConfig c = config();
  c.watch_device_path = false;
  // Without the hint the wait is bounded by the backoff in force: back after 1.0 s, the attempts
  // are at 0.7 and 1.5 s, so about 500 ms; the limit is that 800 ms step plus scheduling slack.
  disconnect_and_return(*this, c, 1000ms, 800.0 + 400.0, "reconnect (backoff only)");
}

TEST_F(ReaderPty, NoDataAfterTheTimeoutAndBackWithData) {
  TestPty pty(link);
  ReaderConfig c = config();
  c.timing.no_data_timeout = 300ms;
  ReaderHarness h(c);
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  pty.write(hmr_line(1));
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= 1; }));
  const auto last_sample = SteadyClock::now();
  // Rejected lines and device messages are not data.
  for (int i = 0; i < 5; ++i) {
    pty.write("garbage\r\n#I\r\n");
    std::this_thread::sleep_for(40ms);
  }
  const auto no_data = h.wait_state(LinkState::no_data, 1, 3000ms);
  ASSERT_TRUE(no_data) << "no no_data report";
  const double ms = ms_between(last_sample, *no_data);
  std::printf("no_data reported %.1f ms after the last valid sample (timeout 300 ms)\n", ms);
  EXPECT_GE(ms, 250.0);
  EXPECT_LT(ms, 1500.0);
  pty.write(hmr_line(2));
  ASSERT_TRUE(h.wait_state(LinkState::connected, 2));
  const ReaderCounters counters = h.reader().counters();
  EXPECT_EQ(counters.no_data_events, 1u);
  EXPECT_EQ(counters.device_messages, 5u);
  EXPECT_EQ(counters.rejected_for(RejectReason::not_a_number), 5u);
}

TEST_F(ReaderPty, CommandsAreWrittenInOrderAndFailWhenDisconnected) {
  auto pty = std::make_unique<TestPty>(link);
  ReaderHarness h(config());
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  std::atomic<int> ok{0};
  for (const char* cmd : {"*S", "*M", "*S"}) {
    h.reader().send_command(cmd, [&](bool written) { ok += written ? 1 : 0; });
  }
  EXPECT_EQ(pty->read_for(300ms), "*S\r\n*M\r\n*S\r\n");
  EXPECT_EQ(ok.load(), 3);
  pty->close();
  ASSERT_TRUE(h.wait_state(LinkState::disconnected));
  std::atomic<int> failed{0};
  h.reader().send_command("*H", [&](bool written) { failed += written ? 0 : 1; });
  ASSERT_TRUE(h.wait([&] { return failed.load() == 1; }, 1000ms));
  EXPECT_EQ(h.reader().counters().commands_failed, 1u);
}

TEST_F(ReaderPty, DeviceMessagesAreNotErrors) {
  TestPty pty(link);
  ReaderHarness h(config());
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  pty.write("HMR3300 V1.20\r\n#I\r\n" + hmr_line(7));
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= 1; }));
  const ReaderCounters c = h.reader().counters();
  EXPECT_EQ(c.device_messages, 2u);
  EXPECT_EQ(c.rejected_total(), 0u);
}

// Issue 11, item 8, through the reader: the multiplexer's log (two instruments' headings in
// turn) gives one heading, the other source's lines are counted, and each source is named once.
TEST_F(ReaderPty, TwoHeadingSourcesOnOneLineGiveOneHeading) {
  TestPty pty(link);
  ReaderConfig c = config();
  c.parser.protocol = Protocol::nmea;
  ReaderHarness h(c);
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  std::string all;
  for (const std::string& line : log_lines("n2kd-183-merrimac.nmea"))
    all += line + "\r\n";
  pty.write(all);
  ASSERT_TRUE(h.wait([&] {
    const ReaderCounters n = h.reader().counters();
    return n.lines_accepted + n.rejected_total() >= 30;
  }));
  for (const CompassSample& s : h.samples()) {
    EXPECT_EQ(s.source.view(), "24HDG");
    EXPECT_EQ(s.heading_sensor_deg, 182.1);
  }
  const ReaderCounters n = h.reader().counters();
  EXPECT_EQ(n.lines_accepted, 7u);
  EXPECT_EQ(n.rejected_for(RejectReason::other_heading_source), 13u);
  EXPECT_EQ(n.rejected_for(RejectReason::unknown_sentence), 10u);  // wind, depth
  const auto events = h.heading_events();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(describe(events[0]), "heading source: using 24HDG (the first one seen)");
  EXPECT_EQ(events[1].source.view(), "04HDM");
}

TEST_F(ReaderPty, MissingDeviceIsRetriedAndCounted) {
  ReaderHarness h(config());  // nothing at the link yet
  const auto lost = h.wait_state(LinkState::disconnected);
  ASSERT_TRUE(lost);
  EXPECT_EQ(h.states().front().cause, std::errc::no_such_file_or_directory);
  std::this_thread::sleep_for(400ms);
  EXPECT_GE(h.reader().counters().open_failures, 3u);  // t=0, 0.1, 0.3 s
  TestPty pty(link);
  ASSERT_TRUE(h.wait_state(LinkState::connected, 1, 3000ms));
  EXPECT_EQ(h.reader().counters().reconnects, 0u) << "the first connection is not a reconnect";
}

TEST(ReaderConfigTest, MisconfigurationThrowsAtStartUp) {
  boost::asio::io_context io;
  ReaderConfig c;
  c.device_path = "/dev/null";
  c.baud_rate = 12345;
  EXPECT_THROW(SerialReader(io, c, {}), std::invalid_argument);
  c.baud_rate = 115200;
  c.max_line_length = 0;
  EXPECT_THROW(SerialReader(io, c, {}), std::invalid_argument);
  c.max_line_length = 128;
  c.init_sequence = {"*S\r\n"};
  EXPECT_THROW(SerialReader(io, c, {}), std::invalid_argument);
  c.init_sequence = {};
  c.device_path.clear();
  EXPECT_THROW(SerialReader(io, c, {}), std::invalid_argument);
  for (unsigned b : {2400u, 4800u, 9600u, 19200u, 38400u, 57600u, 115200u}) {
    EXPECT_TRUE(is_supported_baud_rate(b)) << b;
  }
}

}  // namespace
}  // namespace cgw::serial::test
