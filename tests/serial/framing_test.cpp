// The line framer (fixed memory, resync) and the link state machine (backoff, no_data, hints),
// both pure: driven with bytes and injected times.
#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gateway/serial/line_framer.hpp"
#include "gateway/serial/link_machine.hpp"

namespace cgw::serial {
namespace {

using namespace std::chrono_literals;

struct Framed {
  std::vector<std::string> lines;
  int overflows = 0;
};

Framed frame(LineFramer& f, std::string_view bytes) {
  Framed out;
  f.feed(
      std::span<const char>(bytes.data(), bytes.size()),
      [&](std::string_view l) { out.lines.emplace_back(l); }, [&] { ++out.overflows; });
  return out;
}

TEST(LineFramer, SplitsOnCrLfAnyMixAndSkipsEmptyLines) {
  LineFramer f;
  const Framed r = frame(f, "a\r\nb\nc\r\r\n\nd\n\re");
  EXPECT_EQ(r.lines, (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_EQ(f.pending(), 1u);  // "e" waits for its terminator
  EXPECT_EQ(frame(f, "\r\n").lines, std::vector<std::string>{"e"});
}

TEST(LineFramer, LineSplitAcrossReads) {
  LineFramer f;
  EXPECT_TRUE(frame(f, "123.4, 1").lines.empty());
  EXPECT_TRUE(frame(f, "8.6, -0").lines.empty());
  EXPECT_EQ(frame(f, ".5\r\n").lines, std::vector<std::string>{"123.4, 18.6, -0.5"});
}

TEST(LineFramer, OverlongLineReportedOnceThenResync) {
  LineFramer f(16);
  const std::string big(10240, 'A');
  Framed r = frame(f, big);
  EXPECT_EQ(r.overflows, 1);
  EXPECT_TRUE(r.lines.empty());
  EXPECT_TRUE(f.discarding());
  EXPECT_EQ(f.pending(), 0u);  // memory does not grow: the buffer is fixed
  r = frame(f, big + "tail\r\nok line\r\n");
  EXPECT_EQ(r.overflows, 0);  // the same over-long line, still discarded
  EXPECT_EQ(r.lines, std::vector<std::string>{"ok line"});
  EXPECT_FALSE(f.discarding());
}

TEST(LineFramer, LineOfExactlyTheCapPasses) {
  LineFramer f(8);
  Framed r = frame(f, "12345678\r\n123456789\r\nx\n");
  EXPECT_EQ(r.lines, (std::vector<std::string>{"12345678", "x"}));
  EXPECT_EQ(r.overflows, 1);
}

TEST(LineFramer, UnterminatedGarbageNeverGrowsAnything) {
  LineFramer f(64);
  std::string junk;
  for (int i = 0; i < 100000; ++i)
    junk.push_back(static_cast<char>(32 + (i * 7919) % 90));
  const Framed r = frame(f, junk);
  EXPECT_TRUE(r.lines.empty());
  EXPECT_GE(r.overflows, 1);
  EXPECT_LE(f.pending(), 64u);
  EXPECT_EQ(frame(f, "\n1, 2, 3\n").lines, std::vector<std::string>{"1, 2, 3"});
}

TEST(LineFramer, ResetDropsThePartialLine) {
  LineFramer f;
  frame(f, "partial");
  f.reset();
  EXPECT_EQ(frame(f, "new\n").lines, std::vector<std::string>{"new"});
}

TEST(LineFramer, RejectsABadCapAtStartUp) {
  EXPECT_THROW(LineFramer{0}, std::invalid_argument);
  EXPECT_THROW(LineFramer{kMaxLineLength + 1}, std::invalid_argument);
  EXPECT_NO_THROW(LineFramer{kMaxLineLength});
}

// ---- link machine -----------------------------------------------------------------------------

class LinkMachineTest : public ::testing::Test {
 protected:
  // Starts and lets `n` opens fail, each retried when due; returns the time of the last retry
  // (an open is then in flight).
  Clock::time_point fail_opens(int n) {
    m.handle(LinkEvent::start, t0);
    Clock::time_point now = t0;
    for (int i = 0; i < n; ++i) {
      m.handle(LinkEvent::open_failed, now);
      now = *m.next_wake();
      m.handle(LinkEvent::timer, now);
    }
    return now;
  }

  Clock::time_point t0 = Clock::time_point(std::chrono::hours(1));
  LinkMachine m{LinkTiming{{100ms, 2000ms}, 500ms, 20ms}};
};

TEST_F(LinkMachineTest, StartOpensAndSuccessConnectsAndSendsInit) {
  LinkActions a = m.handle(LinkEvent::start, t0);
  EXPECT_TRUE(a.open_port);
  EXPECT_FALSE(a.notify);
  a = m.handle(LinkEvent::open_succeeded, t0);
  EXPECT_TRUE(a.send_init);
  EXPECT_EQ(a.notify, LinkState::connected);
  EXPECT_EQ(m.next_wake(), t0 + 500ms);  // the no_data deadline
}

TEST_F(LinkMachineTest, BackoffDoublesFrom100msToTheCap) {
  m.handle(LinkEvent::start, t0);
  LinkActions a = m.handle(LinkEvent::open_failed, t0);
  EXPECT_EQ(a.notify, LinkState::disconnected);
  std::vector<std::chrono::milliseconds> delays;
  Clock::time_point now = t0;
  for (int i = 0; i < 7; ++i) {
    const Clock::time_point wake = *m.next_wake();
    delays.push_back(std::chrono::duration_cast<std::chrono::milliseconds>(wake - now));
    EXPECT_FALSE(m.handle(LinkEvent::timer, wake - 1ms).open_port) << "early timer opens nothing";
    now = wake;
    EXPECT_TRUE(m.handle(LinkEvent::timer, now).open_port);
    a = m.handle(LinkEvent::open_failed, now);
    EXPECT_FALSE(a.notify) << "disconnected is reported once";
  }
  EXPECT_EQ(delays, (std::vector<std::chrono::milliseconds>{100ms, 200ms, 400ms, 800ms, 1600ms,
                                                            2000ms, 2000ms}));
}

TEST_F(LinkMachineTest, IoFailureClosesReportsAndRetriesAfter100ms) {
  m.handle(LinkEvent::start, t0);
  m.handle(LinkEvent::open_succeeded, t0);
  const LinkActions a = m.handle(LinkEvent::io_failed, t0 + 3s);
  EXPECT_TRUE(a.close_port);
  EXPECT_FALSE(a.open_port);
  EXPECT_EQ(a.notify, LinkState::disconnected);
  EXPECT_EQ(m.next_wake(), t0 + 3s + 100ms);
}

TEST_F(LinkMachineTest, SuccessResetsTheBackoff) {
  const Clock::time_point now = fail_opens(5);
  m.handle(LinkEvent::open_succeeded, now);
  m.handle(LinkEvent::io_failed, now + 1s);
  EXPECT_EQ(*m.next_wake() - (now + 1s), 100ms);
}

TEST_F(LinkMachineTest, DeviceAppearedSkipsTheRemainingBackoff) {
  const Clock::time_point now = fail_opens(6);  // grow the backoff to the cap
  m.handle(LinkEvent::open_failed, now);
  EXPECT_EQ(*m.next_wake() - now, 2000ms);
  const LinkActions a = m.handle(LinkEvent::device_appeared, now + 300ms);
  EXPECT_TRUE(a.open_port);
  EXPECT_EQ(m.handle(LinkEvent::open_succeeded, now + 300ms).notify, LinkState::connected);
}

TEST_F(LinkMachineTest, HintBurstsAreRateLimited) {
  m.handle(LinkEvent::start, t0);
  m.handle(LinkEvent::open_failed, t0);
  EXPECT_TRUE(m.handle(LinkEvent::device_appeared, t0 + 50ms).open_port);
  m.handle(LinkEvent::open_failed, t0 + 50ms);
  EXPECT_FALSE(m.handle(LinkEvent::device_appeared, t0 + 55ms).open_port);
  EXPECT_EQ(m.next_wake(), t0 + 70ms);  // brought forward to the spacing, not beyond
}

TEST_F(LinkMachineTest, HintIgnoredWhileConnected) {
  m.handle(LinkEvent::start, t0);
  m.handle(LinkEvent::open_succeeded, t0);
  const LinkActions a = m.handle(LinkEvent::device_appeared, t0 + 1s);
  EXPECT_FALSE(a.open_port);
  EXPECT_FALSE(a.close_port);
}

TEST_F(LinkMachineTest, NoDataAfterTimeoutAndBackOnAValidSample) {
  m.handle(LinkEvent::start, t0);
  m.handle(LinkEvent::open_succeeded, t0);
  m.handle(LinkEvent::valid_sample, t0 + 200ms);
  EXPECT_FALSE(m.handle(LinkEvent::timer, t0 + 500ms).notify) << "deadline moved by the sample";
  EXPECT_EQ(m.next_wake(), t0 + 700ms);
  EXPECT_EQ(m.handle(LinkEvent::timer, t0 + 700ms).notify, LinkState::no_data);
  EXPECT_FALSE(m.next_wake().has_value());
  EXPECT_FALSE(m.handle(LinkEvent::timer, t0 + 900ms).notify) << "reported once";
  EXPECT_EQ(m.handle(LinkEvent::valid_sample, t0 + 1s).notify, LinkState::connected);
  EXPECT_EQ(m.state(), LinkState::connected);
}

TEST_F(LinkMachineTest, NoDataCountsFromTheConnection) {
  m.handle(LinkEvent::start, t0);
  m.handle(LinkEvent::open_succeeded, t0);
  EXPECT_EQ(m.handle(LinkEvent::timer, t0 + 500ms).notify, LinkState::no_data);
  const LinkActions a = m.handle(LinkEvent::io_failed, t0 + 600ms);
  EXPECT_EQ(a.notify, LinkState::disconnected);
}

TEST_F(LinkMachineTest, StopClosesAndIgnoresEverythingAfter) {
  m.handle(LinkEvent::start, t0);
  m.handle(LinkEvent::open_succeeded, t0);
  LinkActions a = m.handle(LinkEvent::stop, t0 + 1s);
  EXPECT_TRUE(a.close_port);
  EXPECT_EQ(a.notify, LinkState::disconnected);
  a = m.handle(LinkEvent::timer, t0 + 10s);
  EXPECT_FALSE(a.open_port || a.notify);
  EXPECT_FALSE(m.handle(LinkEvent::start, t0 + 11s).open_port);
}

TEST_F(LinkMachineTest, EventsOutOfPhaseDoNothing) {
  EXPECT_FALSE(m.handle(LinkEvent::open_succeeded, t0).notify);
  EXPECT_FALSE(m.handle(LinkEvent::io_failed, t0).close_port);
  EXPECT_FALSE(m.handle(LinkEvent::valid_sample, t0).notify);
  m.handle(LinkEvent::start, t0);
  EXPECT_FALSE(m.handle(LinkEvent::start, t0).open_port);
}

}  // namespace
}  // namespace cgw::serial
