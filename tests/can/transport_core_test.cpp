// The transport's decision logic with a fake port and a fake clock: ENOBUFS retries (counted, on a
// short timer that backs off), EAGAIN waits, ENETDOWN down/probe/resume, ENODEV reopen with
// backoff, the queue policy while the driver refuses frames, and where the bus state comes from
// (the interface's report; error frames are counted and at most make the core ask again).
#include "can/transport_core.hpp"

#include <deque>
#include <optional>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include <linux/can/error.h>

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
  std::deque<std::error_code> request_results;  // consumed per request; empty = sent
  int requests = 0;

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
  std::error_code request_interface_report() noexcept override {
    ++requests;
    if (request_results.empty()) return {};
    const std::error_code ec = request_results.front();
    request_results.pop_front();
    return ec;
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

// A port that sends batches the way sendmmsg does: the first `accept` frames of a call, then the
// error of the next one. The sample path hands the socket all of a sample's frames at once.
class BatchPort : public FakePort {
 public:
  std::vector<std::size_t> batch_sizes;                         // frames offered per call
  std::deque<std::pair<std::size_t, std::error_code>> results;  // per call; empty = all sent

  BatchWriteResult write_batch(std::span<const TxFrame> frames) noexcept override {
    batch_sizes.push_back(frames.size());
    BatchWriteResult r{frames.size(), {}};
    if (!results.empty()) {
      r = {std::min(results.front().first, frames.size()), results.front().second};
      results.pop_front();
    }
    for (std::size_t i = 0; i < r.sent; ++i)
      written.push_back(frames[i].frame);
    return r;
  }
};

TEST(TransportCore, QueuedFramesGoToThePortInOneBatch) {
  TransportCore core(32, kTimings);
  BatchPort port;
  for (canid_t id = 0x500; id < 0x514; ++id)
    core.push(frame(id, 1), TxClass::periodic);
  EXPECT_EQ(core.service(port, t0).kind, Wakeup::Kind::idle);
  ASSERT_EQ(port.batch_sizes.size(), 2u);
  EXPECT_EQ(port.batch_sizes[0], TransportCore::kMaxBatch);
  EXPECT_EQ(port.batch_sizes[1], 20u - TransportCore::kMaxBatch);
  EXPECT_EQ(port.written.size(), 20u);
  EXPECT_EQ(core.counters().sent, 20u);
  EXPECT_EQ(port.writes, 0) << "no single-frame writes";
}

TEST(TransportCore, APartialBatchKeepsTheUnsentFramesInOrder) {
  TransportCore core(8, kTimings);
  BatchPort port;
  core.push(frame(0x500, 1), TxClass::periodic);
  core.push(frame(0x501, 1), TxClass::periodic);
  core.push(frame(0x540, 7), TxClass::must_deliver);
  port.results = {{1, err(std::errc::resource_unavailable_try_again)}};
  EXPECT_EQ(core.service(port, t0).kind, Wakeup::Kind::when_writable);
  EXPECT_EQ(core.counters().sent, 1u);
  EXPECT_EQ(core.counters().would_block, 1u);
  EXPECT_EQ(core.queued(), 2u);
  core.on_writable();
  EXPECT_EQ(core.service(port, t0 + 1ms).kind, Wakeup::Kind::idle);
  ASSERT_EQ(port.written.size(), 3u);
  EXPECT_EQ(port.written[1].can_id, 0x501u);
  EXPECT_EQ(port.written[2].can_id, 0x540u);
  EXPECT_EQ(core.counters().sent, 3u);
}

TEST(TransportCore, AFatalErrorInABatchDropsOnlyTheFrameThatFailed) {
  TransportCore core(8, kTimings);
  BatchPort port;
  core.push(frame(0x500, 1), TxClass::periodic);
  core.push(frame(0x540, 7), TxClass::must_deliver);
  core.push(frame(0x501, 1), TxClass::periodic);
  port.results = {{1, err(std::errc::invalid_argument)}};
  EXPECT_EQ(core.service(port, t0).kind, Wakeup::Kind::idle);
  ASSERT_EQ(port.written.size(), 2u);
  EXPECT_EQ(port.written[0].can_id, 0x500u);
  EXPECT_EQ(port.written[1].can_id, 0x501u);
  EXPECT_EQ(core.counters().send_errors, 1u);
  EXPECT_EQ(core.counters().must_deliver_failed, 1u);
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

can_frame error_frame(canid_t classes, std::uint8_t controller = 0) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  f.data[1] = controller;
  return f;
}
const can_frame kWarning = error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING);
const can_frame kPassive = error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
const can_frame kBusOff = error_frame(CAN_ERR_BUSOFF);
const can_frame kRestarted = error_frame(CAN_ERR_RESTARTED);

InterfaceReport report(std::string_view kind, std::optional<CanState> state, bool up = true) {
  InterfaceReport r;
  r.index = 3;
  r.up = up;
  r.carrier = up;
  r.set_kind(kind);
  r.can_state = state;
  return r;
}

// What SocketCanTransport::start() does: ask at once, and feed the answer.
void first_report(TransportCore& core, FakePort& port, const InterfaceReport& r,
                  TransportClock::time_point now = t0) {
  core.query_interface_soon(now);
  core.service(port, now);
  ASSERT_TRUE(core.interface_query_in_flight());
  core.on_interface_report(r, now);
}

// Issue 11 item 4: on vcan any local process can send CAN_ERR_FLAG frames, and they drove
// GatewayHealth.BusState through Warning/Passive/BusOff.
TEST(TransportCore, ErrorFramesFromAnyoneDoNotChangeTheBusStateOfAnInterfaceWithoutState) {
  TransportCore core(4, kTimings);
  FakePort port;
  // Before any report, and after one that has no controller state (vcan), alike.
  for (bool reported : {false, true}) {
    if (reported) first_report(core, port, report("vcan", std::nullopt));
    const int requests = port.requests;
    for (const can_frame& f : {kWarning, kPassive, kBusOff, kRestarted, kBusOff}) {
      core.on_error_frame(f, t0 + 10ms);
      EXPECT_EQ(core.bus_state(), BusState::active);
    }
    EXPECT_EQ(core.bus_state_source(), BusStateSource::link_only);
    core.service(port, t0 + 20ms);
    EXPECT_EQ(port.requests, requests) << "error frames on vcan make no queries";
  }
  const TransportCounters c = core.counters();
  EXPECT_EQ(c.error_frames, 10u);
  EXPECT_EQ(c.error_frames_with_state, 10u);
  EXPECT_EQ(c.interface_requeries_on_hint, 0u);
  ASSERT_TRUE(core.interface_report());
  EXPECT_EQ(core.interface_report()->kind(), "vcan");
  // The link still counts.
  core.on_receive_error(err(std::errc::network_down), t0 + 30ms);
  EXPECT_EQ(core.bus_state(), BusState::down);
}

TEST(TransportCore, TheInterfaceStateWinsOverErrorFrames) {
  TransportCore core(4, kTimings);
  FakePort port;
  first_report(core, port, report("can", CanState::error_passive));
  EXPECT_EQ(core.bus_state_source(), BusStateSource::interface);
  EXPECT_EQ(core.bus_state(), BusState::passive);
  core.on_error_frame(kRestarted, t0 + 1ms);  // claims error active
  EXPECT_EQ(core.bus_state(), BusState::passive);
  core.on_error_frame(kBusOff, t0 + 2ms);
  EXPECT_EQ(core.bus_state(), BusState::passive);
  // The interface, asked again, says what is true.
  core.service(port, t0 + 100ms);
  EXPECT_EQ(port.requests, 2);
  core.on_interface_report(report("can", CanState::bus_off), t0 + 101ms);
  EXPECT_EQ(core.bus_state(), BusState::bus_off);
  core.on_error_frame(kRestarted, t0 + 102ms);
  EXPECT_EQ(core.bus_state(), BusState::bus_off);
  core.on_interface_report(report("can", CanState::error_active), t0 + 250ms);
  EXPECT_EQ(core.bus_state(), BusState::active);
}

TEST(TransportCore, AnErrorFrameTriggersARequeryNotAStateChange) {
  TransportCore core(4, kTimings);
  FakePort port;
  first_report(core, port, report("can", CanState::error_active));
  EXPECT_EQ(core.next_interface_query_at(), t0 + 1s);  // the slow poll

  core.on_error_frame(kPassive, t0 + 10ms);
  EXPECT_EQ(core.bus_state(), BusState::active);
  // Brought forward, but not sooner than state_requery_min_gap after the last query.
  EXPECT_EQ(core.next_interface_query_at(), t0 + 100ms);
  core.service(port, t0 + 50ms);
  EXPECT_EQ(port.requests, 1);
  core.service(port, t0 + 100ms);
  EXPECT_EQ(port.requests, 2);
  EXPECT_EQ(core.next_interface_query_at(), t0 + 1100ms);  // the in-flight query's deadline
  core.on_interface_report(report("can", CanState::error_passive), t0 + 101ms);
  EXPECT_EQ(core.bus_state(), BusState::passive);

  // A flood of error frames: at most one query per 100 ms.
  auto now = t0 + 101ms;
  for (int i = 0; i < 1000; ++i) {
    now += 1ms;
    core.on_error_frame(i % 2 ? kBusOff : kWarning, now);
    core.service(port, now);
    if (core.interface_query_in_flight())
      core.on_interface_report(report("can", CanState::error_passive), now);
  }
  EXPECT_GE(port.requests, 2 + 9);
  EXPECT_LE(port.requests, 2 + 10);
  EXPECT_EQ(core.bus_state(), BusState::passive);
  const TransportCounters c = core.counters();
  EXPECT_EQ(c.error_frames, 1001u);
  EXPECT_EQ(c.interface_queries, static_cast<std::uint64_t>(port.requests));
  EXPECT_GE(c.interface_requeries_on_hint, 10u);
}

TEST(TransportCore, TheInterfaceIsPolledWhileTheLinkIsUpAndAskedAtOnceWhenItComesBack) {
  TransportCore core(4, kTimings);
  FakePort port;
  first_report(core, port, report("can", CanState::error_warning));
  core.service(port, t0 + 999ms);
  EXPECT_EQ(port.requests, 1);
  core.service(port, t0 + 1s);
  EXPECT_EQ(port.requests, 2);
  core.on_interface_report(report("can", CanState::error_warning), t0 + 1s);

  // Down: no queries, the state is Down.
  core.on_receive_error(err(std::errc::network_down), t0 + 1500ms);
  EXPECT_EQ(core.bus_state(), BusState::down);
  EXPECT_EQ(core.next_interface_query_at(), std::nullopt);
  port.link = LinkState::down;
  core.service(port, t0 + 1700ms);
  core.service(port, t0 + 2100ms);
  EXPECT_EQ(port.requests, 2);

  // Up again: error active until the interface, asked at once, says otherwise.
  port.link = LinkState::up;
  core.service(port, t0 + 2300ms);
  EXPECT_EQ(port.requests, 3);
  EXPECT_EQ(core.bus_state(), BusState::active);
  core.on_interface_report(report("can", CanState::error_passive), t0 + 2300ms);
  EXPECT_EQ(core.bus_state(), BusState::passive);
}

TEST(TransportCore, AStoppedControllerIsDown) {
  TransportCore core(4, kTimings);
  FakePort port;
  first_report(core, port, report("can", CanState::stopped, false));
  EXPECT_EQ(core.bus_state(), BusState::down);
  EXPECT_EQ(core.bus_state_source(), BusStateSource::interface);
}

TEST(TransportCore, FailedQueriesKeepTheLastStateUntilSeveralInARowFallBackToTheLinkOnly) {
  TransportCore core(4, kTimings);
  FakePort port;
  first_report(core, port, report("can", CanState::bus_off));
  auto now = t0;
  // Unanswered: the deadline passes.
  now += 1s;
  core.service(port, now);
  EXPECT_TRUE(core.interface_query_in_flight());
  now += 1s;
  core.service(port, now);  // timed out; the next poll is a second later
  EXPECT_FALSE(core.interface_query_in_flight());
  EXPECT_EQ(core.counters().interface_query_failures, 1u);
  EXPECT_EQ(core.bus_state(), BusState::bus_off);
  // Refused at once (sendto failed), then answered with an error.
  port.request_results = {err(std::errc::no_buffer_space)};
  now += 1s;
  core.service(port, now);
  EXPECT_EQ(core.counters().interface_query_failures, 2u);
  EXPECT_EQ(core.bus_state(), BusState::bus_off);
  EXPECT_EQ(core.bus_state_source(), BusStateSource::interface);
  now += 1s;
  core.service(port, now);
  core.on_interface_query_failed(err(std::errc::bad_message), now);
  EXPECT_EQ(core.counters().interface_query_failures, 3u);
  EXPECT_EQ(core.bus_state_source(), BusStateSource::link_only);
  EXPECT_EQ(core.bus_state(), BusState::active);
  EXPECT_FALSE(core.interface_report());
  // Polling goes on, and an answer brings the interface back as the source.
  now += 1s;
  core.service(port, now);
  core.on_interface_report(report("can", CanState::error_warning), now);
  EXPECT_EQ(core.bus_state(), BusState::warning);
  EXPECT_EQ(core.counters().interface_queries, 5u);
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
