// The transport's decision logic with a fake port and a fake clock: ENOBUFS retries (counted, on a
// short timer that backs off), EAGAIN waits, ENETDOWN down/probe/resume, ENODEV reopen with
// backoff, and the queue policy while the driver refuses frames.
#include "can/transport_core.hpp"

#include <deque>
#include <vector>

#include <gtest/gtest.h>

#include "tests/can/test_frames.hpp"

namespace {

using namespace cgw::can;
using namespace std::chrono_literals;

class FakePort : public CanPort {
 public:
  std::deque<std::error_code> write_results;  // consumed per write; empty = success
  std::vector<can_frame> written;             // frames the "kernel" accepted
  int writes = 0;
  LinkState link = LinkState::up;
  std::deque<std::error_code> reopen_results;
  int reopens = 0;
  int probes = 0;

  std::error_code write(const can_frame& f) noexcept override {
    ++writes;
    if (!write_results.empty()) {
      const std::error_code ec = write_results.front();
      write_results.pop_front();
      if (ec) return ec;
    }
    written.push_back(f);
    return {};
  }
  LinkState probe_link() noexcept override {
    ++probes;
    return link;
  }
  std::error_code reopen() noexcept override {
    ++reopens;
    if (reopen_results.empty()) return {};
    const std::error_code ec = reopen_results.front();
    reopen_results.pop_front();
    return ec;
  }
};

std::error_code err(std::errc e) {
  return std::make_error_code(e);
}

using test::frame;

const TransportTimings kTimings{};  // 2 ms .. 50 ms, probe 200 ms, reopen 50 ms .. 2 s
const TransportClock::time_point t0{std::chrono::seconds(1000)};

TEST(TransportCore, SendsEverythingWhenTheDriverAccepts) {
  TransportCore core(8, kTimings);
  FakePort port;
  core.push(frame(0x500, 1), TxClass::periodic);
  core.push(frame(0x540, 1), TxClass::must_deliver);
  EXPECT_EQ(core.service(port, t0).kind, Wakeup::Kind::idle);
  EXPECT_EQ(port.written.size(), 2u);
  EXPECT_EQ(core.counters().sent, 2u);
  EXPECT_EQ(core.queued(), 0u);
}

TEST(TransportCore, EnobufsKeepsTheFrameAndRetriesOnAShortTimerThatBacksOff) {
  TransportCore core(8, kTimings);
  FakePort port;
  port.write_results = {err(std::errc::no_buffer_space), err(std::errc::no_buffer_space),
                        err(std::errc::no_buffer_space)};
  core.push(frame(0x540, 7), TxClass::must_deliver);

  Wakeup w = core.service(port, t0);
  EXPECT_EQ(w, (Wakeup{Wakeup::Kind::at_time, t0 + 2ms}));
  // Calling early does not hammer the driver.
  EXPECT_EQ(core.service(port, t0 + 1ms), w);
  EXPECT_EQ(port.writes, 1);
  w = core.service(port, t0 + 2ms);
  EXPECT_EQ(w, (Wakeup{Wakeup::Kind::at_time, t0 + 2ms + 4ms}));
  w = core.service(port, t0 + 6ms);
  EXPECT_EQ(w, (Wakeup{Wakeup::Kind::at_time, t0 + 6ms + 8ms}));
  EXPECT_EQ(core.service(port, t0 + 14ms).kind, Wakeup::Kind::idle);

  const TransportCounters c = core.counters();
  EXPECT_EQ(c.enobufs, 3u);
  EXPECT_EQ(c.sent, 1u);
  EXPECT_EQ(c.frames_not_sent(), 0u);
  ASSERT_EQ(port.written.size(), 1u);
  EXPECT_EQ(port.written[0].data[0], 7);
  EXPECT_EQ(core.bus_state(), BusState::active);
}

TEST(TransportCore, EnobufsBackoffIsCappedAndResetBySuccess) {
  TransportCore core(8, kTimings);
  FakePort port;
  for (int i = 0; i < 10; ++i)
    port.write_results.push_back(err(std::errc::no_buffer_space));
  core.push(frame(0x500, 1), TxClass::periodic);
  auto now = t0;
  Wakeup w = core.service(port, now);
  std::vector<std::chrono::nanoseconds> delays;
  for (int i = 0; i < 10; ++i) {
    delays.push_back(w.at - now);
    now = w.at;
    w = core.service(port, now);
  }
  EXPECT_EQ(delays.front(), 2ms);
  EXPECT_EQ(delays.back(), 50ms);
  EXPECT_EQ(w.kind, Wakeup::Kind::idle);
  port.write_results = {err(std::errc::no_buffer_space)};
  core.push(frame(0x500, 2), TxClass::periodic);
  EXPECT_EQ(core.service(port, now), (Wakeup{Wakeup::Kind::at_time, now + 2ms}));
}

TEST(TransportCore, WhileTheDriverRefusesThePeriodicValueIsReplacedAndAcksAreKept) {
  TransportCore core(4, kTimings);
  FakePort port;
  port.write_results = {err(std::errc::no_buffer_space)};
  core.push(frame(0x500, 1), TxClass::periodic);
  Wakeup w = core.service(port, t0);  // refused: frame 1 stays queued
  ASSERT_EQ(w.kind, Wakeup::Kind::at_time);
  for (std::uint8_t v = 2; v <= 20; ++v) {
    EXPECT_EQ(core.push(frame(0x500, v), TxClass::periodic), PushResult::replaced);
    core.service(port, t0 + 1ms);  // still waiting for the timer: sends nothing
  }
  core.push(frame(0x540, 1), TxClass::must_deliver);
  core.push(frame(0x540, 2), TxClass::must_deliver);
  EXPECT_EQ(port.writes, 1);
  EXPECT_EQ(core.service(port, w.at).kind, Wakeup::Kind::idle);
  ASSERT_EQ(port.written.size(), 3u);
  EXPECT_EQ(port.written[0].can_id, 0x500u);
  EXPECT_EQ(port.written[0].data[0], 20);  // latest value wins
  EXPECT_EQ(port.written[1].data[0], 1);
  EXPECT_EQ(port.written[2].data[0], 2);
  const TransportCounters c = core.counters();
  EXPECT_EQ(c.queue.replaced, 19u);
  EXPECT_EQ(c.enobufs, 1u);
  EXPECT_EQ(c.frames_not_sent(), 19u);
  EXPECT_EQ(c.must_deliver_failed, 0u);
}

TEST(TransportCore, WouldBlockWaitsForWritability) {
  TransportCore core(4, kTimings);
  FakePort port;
  port.write_results = {err(std::errc::resource_unavailable_try_again)};
  core.push(frame(0x500, 1), TxClass::periodic);
  EXPECT_EQ(core.service(port, t0).kind, Wakeup::Kind::when_writable);
  EXPECT_EQ(core.service(port, t0).kind, Wakeup::Kind::when_writable);  // no busy loop
  EXPECT_EQ(port.writes, 1);
  core.on_writable();
  EXPECT_EQ(core.service(port, t0).kind, Wakeup::Kind::idle);
  EXPECT_EQ(core.counters().would_block, 1u);
  EXPECT_EQ(port.written.size(), 1u);
}

TEST(TransportCore, NetworkDownKeepsQueueProbesAndResumes) {
  TransportCore core(4, kTimings);
  FakePort port;
  port.write_results = {err(std::errc::network_down)};
  core.push(frame(0x540, 1), TxClass::must_deliver);
  Wakeup w = core.service(port, t0);
  EXPECT_EQ(w, (Wakeup{Wakeup::Kind::at_time, t0 + 200ms}));
  EXPECT_EQ(core.bus_state(), BusState::down);
  EXPECT_EQ(core.link(), LinkState::down);
  EXPECT_EQ(core.counters().link_down_events, 1u);

  port.link = LinkState::down;
  w = core.service(port, t0 + 200ms);
  EXPECT_EQ(w, (Wakeup{Wakeup::Kind::at_time, t0 + 400ms}));
  EXPECT_EQ(port.probes, 1);
  core.push(frame(0x500, 1), TxClass::periodic);
  core.push(frame(0x500, 2), TxClass::periodic);
  EXPECT_EQ(core.queued(), 2u);

  port.link = LinkState::up;
  w = core.service(port, t0 + 400ms);
  EXPECT_EQ(w.kind, Wakeup::Kind::idle);
  EXPECT_EQ(core.bus_state(), BusState::active);
  ASSERT_EQ(port.written.size(), 2u);
  EXPECT_EQ(port.written[0].can_id, 0x540u);  // the ack survived the outage
  EXPECT_EQ(port.written[1].data[0], 2);      // and the latest periodic value
  EXPECT_EQ(core.counters().link_down_events, 1u);
  EXPECT_EQ(core.counters().reopens, 0u);  // ENETDOWN never reopens
}

TEST(TransportCore, StaleNetworkDownRightAfterTheLinkCameBackIsRetriedAtOnce) {
  TransportCore core(4, kTimings);
  FakePort port;
  core.on_receive_error(err(std::errc::network_down), t0);
  EXPECT_EQ(core.bus_state(), BusState::down);
  port.write_results = {err(std::errc::network_down)};  // the socket's pending error
  core.push(frame(0x500, 1), TxClass::periodic);
  EXPECT_EQ(core.service(port, t0 + 200ms).kind, Wakeup::Kind::idle);
  EXPECT_EQ(port.written.size(), 1u);
  EXPECT_EQ(core.bus_state(), BusState::active);
}

TEST(TransportCore, DeviceGoneReopensWithExponentialBackoff) {
  TransportCore core(4, kTimings);
  FakePort port;
  port.write_results = {err(std::errc::no_such_device)};
  core.push(frame(0x540, 1), TxClass::must_deliver);
  Wakeup w = core.service(port, t0);
  EXPECT_EQ(w, (Wakeup{Wakeup::Kind::at_time, t0 + 50ms}));
  EXPECT_EQ(core.link(), LinkState::gone);
  EXPECT_EQ(core.bus_state(), BusState::down);

  port.reopen_results = {err(std::errc::no_such_device), err(std::errc::no_such_device),
                         err(std::errc::no_such_device)};
  auto now = w.at;
  std::vector<std::chrono::nanoseconds> delays;
  for (int i = 0; i < 3; ++i) {
    w = core.service(port, now);
    delays.push_back(w.at - now);
    now = w.at;
  }
  EXPECT_EQ(delays, (std::vector<std::chrono::nanoseconds>{100ms, 200ms, 400ms}));
  EXPECT_EQ(port.reopens, 3);

  // The interface is back: reopen succeeds, the link is probed, the ack goes out.
  w = core.service(port, now);
  EXPECT_EQ(w.kind, Wakeup::Kind::idle);
  EXPECT_EQ(core.link(), LinkState::up);
  EXPECT_EQ(port.written.size(), 1u);
  const TransportCounters c = core.counters();
  EXPECT_EQ(c.device_gone_events, 1u);
  EXPECT_EQ(c.reopen_attempts, 4u);
  EXPECT_EQ(c.reopens, 1u);
}

TEST(TransportCore, ReopenBackoffIsCapped) {
  TransportTimings t = kTimings;
  t.reopen_max = 300ms;
  TransportCore core(4, t);
  FakePort port;
  core.on_receive_error(err(std::errc::no_such_device), t0);
  for (int i = 0; i < 10; ++i)
    port.reopen_results.push_back(err(std::errc::no_such_device));
  auto now = t0 + 50ms;
  std::vector<std::chrono::nanoseconds> delays;
  for (int i = 0; i < 10; ++i) {
    const Wakeup w = core.service(port, now);
    delays.push_back(w.at - now);
    now = w.at;
  }
  EXPECT_EQ(delays[0], 100ms);
  EXPECT_EQ(delays[1], 200ms);
  for (std::size_t i = 2; i < delays.size(); ++i)
    EXPECT_EQ(delays[i], 300ms) << i;
}

TEST(TransportCore, ReopenedOnADownInterfaceWaitsForTheLink) {
  TransportCore core(4, kTimings);
  FakePort port;
  core.on_receive_error(err(std::errc::no_such_device), t0);  // ENODEV seen by the receiver
  port.link = LinkState::down;
  Wakeup w = core.service(port, t0 + 50ms);
  EXPECT_EQ(port.reopens, 1);
  EXPECT_EQ(core.link(), LinkState::down);
  EXPECT_EQ(w, (Wakeup{Wakeup::Kind::at_time, t0 + 250ms}));
  port.link = LinkState::up;
  EXPECT_EQ(core.service(port, t0 + 250ms).kind, Wakeup::Kind::idle);
  EXPECT_EQ(core.link(), LinkState::up);
}

TEST(TransportCore, ProbeThatFindsTheInterfaceGoneSwitchesToReopen) {
  TransportCore core(4, kTimings);
  FakePort port;
  core.on_receive_error(err(std::errc::network_down), t0);
  port.link = LinkState::gone;
  const Wakeup w = core.service(port, t0 + 200ms);
  EXPECT_EQ(core.link(), LinkState::gone);
  EXPECT_EQ(w, (Wakeup{Wakeup::Kind::at_time, t0 + 250ms}));
}

TEST(TransportCore, OtherSendErrorsDropTheFrameAndCountMustDeliverSeparately) {
  TransportCore core(4, kTimings);
  FakePort port;
  port.write_results = {err(std::errc::invalid_argument), err(std::errc::message_size)};
  core.push(frame(0x500, 1), TxClass::periodic);
  core.push(frame(0x540, 1), TxClass::must_deliver);
  core.push(frame(0x510, 1), TxClass::periodic);
  EXPECT_EQ(core.service(port, t0).kind, Wakeup::Kind::idle);
  const TransportCounters c = core.counters();
  EXPECT_EQ(c.send_errors, 2u);
  EXPECT_EQ(c.must_deliver_failed, 1u);
  EXPECT_EQ(c.sent, 1u);
  EXPECT_EQ(c.frames_not_sent(), 2u);
}

TEST(TransportCore, ErrorFramesDriveTheBusState) {
  TransportCore core(4, kTimings);
  can_frame busoff{};
  busoff.can_id = CAN_ERR_FLAG | 0x40;  // CAN_ERR_BUSOFF
  busoff.len = 8;
  core.on_error_frame(busoff);
  EXPECT_EQ(core.bus_state(), BusState::bus_off);
  EXPECT_EQ(core.counters().error_frames, 1u);
  core.on_frame_received();
  EXPECT_EQ(core.bus_state(), BusState::active);
  EXPECT_EQ(core.counters().frames_received, 1u);
}

TEST(TransportCore, RxQueueOverflowCountsTheKernelsRunningTotal) {
  TransportCore core(4, kTimings);
  core.on_rx_queue_overflow(3);
  core.on_rx_queue_overflow(3);
  core.on_rx_queue_overflow(10);
  EXPECT_EQ(core.counters().rx_queue_overflow_drops, 10u);
}

TEST(SendErrorClass, Mapping) {
  EXPECT_EQ(classify_send_error(err(std::errc::no_buffer_space)), SendErrorClass::retry_later);
  EXPECT_EQ(classify_send_error(err(std::errc::network_down)), SendErrorClass::link_down);
  EXPECT_EQ(classify_send_error(err(std::errc::no_such_device)), SendErrorClass::device_gone);
  EXPECT_EQ(classify_send_error(err(std::errc::no_such_device_or_address)),
            SendErrorClass::device_gone);
  EXPECT_EQ(classify_send_error(err(std::errc::operation_would_block)),
            SendErrorClass::wait_writable);
  EXPECT_EQ(classify_send_error(err(std::errc::invalid_argument)), SendErrorClass::fatal);
}

}  // namespace
