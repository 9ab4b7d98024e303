// The SocketCAN transport on real sockets (vcan0, under tools/vcan-run, as root): kernel filters
// and timestamps, recvmmsg batches and receive-queue overflow, error frames from anyone (counted,
// never the bus state: vcan reports no controller state), the rtnetlink query on vcan0, ENOBUFS
// from a full qdisc (sch_plug holds frames until released), and the interface going down/up and
// being deleted/recreated while a sender runs.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include <boost/asio/buffer.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include "can/link_query.hpp"
#include "can/messages.hpp"
#include "can/raw_protocol.hpp"
#include "can/socket_can_transport.hpp"
#include "tests/can/test_frames.hpp"

namespace {

using namespace cgw::can;
using namespace std::chrono_literals;

// Runs the io_context until `done()` holds or `limit` passes (UML under load is slow, so tests
// wait for conditions, not for fixed times); returns done().
template <class Pred>
bool run_until(boost::asio::io_context& io, Pred done,
               std::chrono::milliseconds limit = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    io.restart();
    io.run_for(10ms);
  }
  return done();
}

void sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  ASSERT_EQ(rc, 0) << cmd;
}

// A plain second socket on vcan0 that sees what the transport puts on the bus.
class Listener {
 public:
  explicit Listener(boost::asio::io_context& io, can_err_mask_t errors = 0) : sock_(io) {
    reopen(errors);
  }
  void reopen(can_err_mask_t errors = 0) {
    boost::system::error_code ec;
    sock_.close(ec);
    sock_.open(RawProtocol{});
    std::error_code sec;
    const int index = interface_index("vcan0", sec);
    ASSERT_FALSE(sec) << sec.message();
    if (errors != 0) sock_.set_option(ErrorFilter(errors));
    sock_.non_blocking(true);
    sock_.bind(RawEndpoint(index));
  }
  // Frames received so far (errors such as a one-off ENETDOWN are skipped).
  std::vector<can_frame> drain() {
    std::vector<can_frame> out;
    for (int i = 0; i < 100000; ++i) {
      can_frame f{};
      boost::system::error_code ec;
      const std::size_t n = sock_.receive(boost::asio::buffer(&f, sizeof f), 0, ec);
      if (ec == boost::asio::error::would_block) break;
      if (ec) continue;
      if (n == sizeof f) out.push_back(f);
    }
    return out;
  }
  void send(const can_frame& f) { sock_.send(boost::asio::buffer(&f, sizeof f)); }

 private:
  RawProtocol::socket sock_;
};

using test::frame;

TransportConfig config(std::vector<can_filter> filters = {}) {
  TransportConfig c;
  c.interface = "vcan0";
  c.filters = std::move(filters);
  c.tx_capacity = 8;
  return c;
}

TEST(SocketCanTransport, StartOnAMissingInterfaceThrowsWithTheErrnoText) {
  boost::asio::io_context io;
  TransportConfig c = config();
  c.interface = "nosuchcan3";
  SocketCanTransport t(io.get_executor(), c, {});
  try {
    t.start();
    FAIL() << "start() should throw";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::errc::no_such_device);
    EXPECT_NE(std::string(e.what()).find("nosuchcan3"), std::string::npos) << e.what();
  }
}

TEST(SocketCanTransport, ReceivesOnlyFilteredFramesWithKernelTimestamps) {
  boost::asio::io_context io;
  const IdScheme ids = default_scheme(false, 2);
  std::vector<ReceivedFrame> got;
  SocketCanTransport t(io.get_executor(), config(gateway_receive_filters(ids)),
                       [&](const ReceivedFrame& f) { got.push_back(f); });
  t.start();
  Listener peer(io);

  const auto before = std::chrono::system_clock::now();
  peer.send(encode(GatewayCommandMsg{Opcode::request_status, 1, 0}, ids));  // ours
  peer.send(encode(GatewayCommandMsg{Opcode::request_status, 2, 0}, default_scheme(false, 3)));
  peer.send(frame(0x123, 1));
  peer.send(encode(CompassHeadingMsg{}, ids));
  peer.send(encode(GatewayCommandMsg{Opcode::abort_calibration, 3, 0}, ids));  // ours
  // Frames arrive in order: once the last one is in, the ones in between were filtered out.
  ASSERT_TRUE(run_until(io, [&] { return got.size() >= 2; }));
  const auto after = std::chrono::system_clock::now();

  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(decode<GatewayCommandMsg>(got[0].frame, ids)->sequence, 1);
  EXPECT_EQ(decode<GatewayCommandMsg>(got[1].frame, ids)->sequence, 3);
  for (const ReceivedFrame& f : got) {
    ASSERT_TRUE(f.kernel_time);
    EXPECT_GE(*f.kernel_time, before - 1ms);
    EXPECT_LE(*f.kernel_time, after);
    EXPECT_TRUE(f.from_local_host);
    EXPECT_FALSE(f.own_echo);
  }
  EXPECT_LE(*got[0].kernel_time, *got[1].kernel_time);
  EXPECT_EQ(t.counters().frames_received, 2u);

  // Our own frames reach other local sockets (loopback) but not ourselves.
  t.send(encode(GatewayCommandMsg{Opcode::request_status, 9, 0}, ids), TxClass::must_deliver);
  std::vector<can_frame> seen;
  ASSERT_TRUE(run_until(io, [&] {
    for (const can_frame& f : peer.drain())
      seen.push_back(f);
    return !seen.empty();
  }));
  EXPECT_EQ(seen.back().can_id, can_id(MessageKind::gateway_command, ids));
  peer.send(frame(0x123, 2));  // a frame after ours: once it is handled, ours was not delivered
  io.restart();
  io.run_for(100ms);
  EXPECT_EQ(got.size(), 2u);
}

// Issue 11 item 4: error frames from anyone. Any local process can send CAN_ERR_FLAG frames on
// vcan0 (here a second raw socket claims warning, error-passive and bus-off); vcan reports no
// controller state, so BusState stays Active and the frames are only counted.
TEST(SocketCanTransport, ErrorFramesFromAnyoneDoNotChangeTheBusStateOfVcan) {
  boost::asio::io_context io;
  std::vector<BusState> changes;
  SocketCanTransport t(io.get_executor(), config(), {}, [&](BusState s) { changes.push_back(s); });
  t.start();
  // Known when start() returns: what the gateway logs.
  EXPECT_EQ(t.bus_state_source(), BusStateSource::link_only);
  const std::optional<InterfaceReport> report = t.interface_report();
  ASSERT_TRUE(report);
  EXPECT_EQ(report->kind(), "vcan");
  EXPECT_TRUE(report->up);
  EXPECT_EQ(report->can_state, std::nullopt);
  EXPECT_EQ(report->error_counters, std::nullopt);

  Listener injector(io);
  const auto inject = [&](canid_t classes, std::uint8_t crtl) {
    can_frame e{};
    e.can_id = CAN_ERR_FLAG | classes;
    e.len = CAN_ERR_DLC;
    e.data[1] = crtl;
    const auto before = t.counters().error_frames;
    injector.send(e);
    EXPECT_TRUE(run_until(io, [&] { return t.counters().error_frames > before; }));
    EXPECT_EQ(t.bus_state(), BusState::active);
  };
  inject(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING);
  inject(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  inject(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  inject(CAN_ERR_BUSOFF, 0);
  inject(CAN_ERR_RESTARTED, 0);
  io.restart();
  io.run_for(50ms);
  EXPECT_EQ(t.bus_state(), BusState::active);
  EXPECT_TRUE(changes.empty());
  const TransportCounters c = t.counters();
  EXPECT_EQ(c.error_frames, 5u);
  EXPECT_EQ(c.error_frames_with_state, 5u);
  EXPECT_EQ(c.frames_received, 0u);  // error frames are not data
  EXPECT_EQ(c.interface_requeries_on_hint, 0u);
  EXPECT_EQ(c.interface_query_failures, 0u);
  EXPECT_GE(c.interface_queries, 1u);
  EXPECT_EQ(t.bus_state_source(), BusStateSource::link_only);
}

TEST(LinkQuery, Vcan0IsKindVcanWithoutControllerStateAndAMissingIndexIsEnodev) {
  boost::asio::io_context io;
  LinkQuery q(io.get_executor());
  ASSERT_FALSE(q.open());
  std::error_code ec;
  const int index = interface_index("vcan0", ec);
  ASSERT_FALSE(ec);
  const LinkReply r = q.query(index, 2s);
  ASSERT_EQ(r.kind, LinkReplyKind::report) << r.error;
  EXPECT_EQ(r.report.index, index);
  EXPECT_EQ(r.report.kind(), "vcan");
  EXPECT_TRUE(r.report.up);
  EXPECT_EQ(r.report.can_state, std::nullopt);
  EXPECT_EQ(r.report.error_counters, std::nullopt);

  const LinkReply missing = q.query(99999, 2s);
  EXPECT_EQ(missing.kind, LinkReplyKind::error);
  EXPECT_EQ(missing.error, ENODEV);

  sh("ip link set vcan0 down");
  const LinkReply down = q.query(index, 2s);
  ASSERT_EQ(down.kind, LinkReplyKind::report);
  EXPECT_FALSE(down.report.up);
  EXPECT_EQ(down.report.can_state, std::nullopt);  // vcan has no STOPPED either
  sh("ip link set vcan0 up");
}

// The receive path takes frames in recvmmsg batches: a burst queued at once arrives complete,
// in order, each with its own kernel timestamp, in a handful of system calls.
TEST(SocketCanTransport, ABurstOf200FramesArrivesInOrderWithTimestampsInFewCalls) {
  boost::asio::io_context io;
  std::vector<ReceivedFrame> got;
  std::vector<TransportClock::time_point> batch_times;
  SocketCanTransport* transport = nullptr;
  SocketCanTransport t(io.get_executor(), config({{0x100, CAN_SFF_MASK | CAN_EFF_FLAG}}),
                       [&](const ReceivedFrame& f) {
                         got.push_back(f);
                         batch_times.push_back(transport->receive_time());
                       });
  transport = &t;
  t.start();
  io.restart();
  io.run_for(20ms);  // start()'s posted work
  const auto calls_before = t.counters().receive_calls;
  Listener peer(io);
  const auto steady_before = TransportClock::now();
  const auto before = std::chrono::system_clock::now();
  constexpr int kBurst = 200;  // fits the default receive buffer (about 270 frames on 6.1)
  for (int i = 0; i < kBurst; ++i) {
    can_frame f{};
    f.can_id = 0x100;
    f.len = 2;
    f.data[0] = static_cast<std::uint8_t>(i & 0xff);
    f.data[1] = static_cast<std::uint8_t>(i >> 8);
    peer.send(f);
  }
  const auto after_send = std::chrono::system_clock::now();
  ASSERT_TRUE(run_until(io, [&] { return got.size() >= kBurst; }));
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kBurst));
  for (int i = 0; i < kBurst; ++i) {
    const ReceivedFrame& f = got[static_cast<std::size_t>(i)];
    ASSERT_EQ(f.frame.data[0] | (f.frame.data[1] << 8), i) << "out of order at " << i;
    ASSERT_TRUE(f.kernel_time) << i;
    EXPECT_GE(*f.kernel_time, before - 1ms);
    EXPECT_LE(*f.kernel_time, after_send + 1ms);
    if (i > 0) {
      EXPECT_LE(*got[static_cast<std::size_t>(i) - 1].kernel_time, *f.kernel_time);
    }
    EXPECT_TRUE(f.from_local_host);
    EXPECT_FALSE(f.own_echo);
  }
  // One clock reading per receive turn, handed to the frame handler.
  EXPECT_GE(batch_times.front(), steady_before);
  EXPECT_LE(batch_times.back(), TransportClock::now());
  EXPECT_TRUE(std::is_sorted(batch_times.begin(), batch_times.end()));
  EXPECT_LE(std::set<TransportClock::time_point>(batch_times.begin(), batch_times.end()).size(),
            7u);
  const TransportCounters c = t.counters();
  EXPECT_EQ(c.frames_received, static_cast<std::uint64_t>(kBurst));
  EXPECT_EQ(c.rx_queue_overflow_drops, 0u);
  EXPECT_EQ(c.receive_errors, 0u);
  // 200 frames queued at once: ceil(200 / 32) = 7 calls if they were all there at the first;
  // one recvmsg per frame would be 200 (plus one EAGAIN per readiness).
  const auto calls = c.receive_calls - calls_before;
  EXPECT_GE(calls, 7u);
  EXPECT_LE(calls, 20u);
  std::printf("200 frames in %llu receive calls\n", static_cast<unsigned long long>(calls));
}

// SO_RXQ_OVFL: with a small receive buffer and the io thread busy elsewhere, a flood overflows
// the socket's queue; the kernel's drop count reaches the transport with the next frame queued
// after the drops, and every frame sent is either received or counted as dropped.
TEST(SocketCanTransport, AFullReceiveQueueIsCountedAsRxQueueOverflowDrops) {
  boost::asio::io_context io;
  int received = 0;
  TransportConfig c = config({{0x100, CAN_SFF_MASK | CAN_EFF_FLAG}});
  c.receive_buffer_bytes = 4096;  // the kernel doubles it: room for about 11 frames
  SocketCanTransport t(io.get_executor(), c, [&](const ReceivedFrame&) { ++received; });
  t.start();
  io.restart();
  io.run_for(20ms);
  Listener peer(io);
  // The io thread does not run while the peer floods: nothing drains the transport's queue.
  constexpr int kFlood = 300;
  for (int i = 0; i < kFlood; ++i)
    peer.send(frame(0x100, static_cast<std::uint8_t>(i)));
  ASSERT_TRUE(run_until(io, [&] { return received > 0; }));
  io.restart();
  io.run_for(100ms);
  EXPECT_LT(received, kFlood);
  EXPECT_EQ(t.counters().rx_queue_overflow_drops, 0u) << "no frame queued after the drops yet";
  peer.send(frame(0x100, 0xEE));  // carries the drop count
  const int before = received;
  ASSERT_TRUE(run_until(io, [&] { return received > before; }));
  const TransportCounters k = t.counters();
  EXPECT_GT(k.rx_queue_overflow_drops, 0u);
  EXPECT_EQ(static_cast<std::uint64_t>(received) + k.rx_queue_overflow_drops,
            static_cast<std::uint64_t>(kFlood + 1))
      << received << " received, " << k.rx_queue_overflow_drops << " dropped";
}

// sch_plug queues frames in the qdisc until told to release them; with a 64-byte limit it holds
// four 16-byte CAN frames and answers the fifth with ENOBUFS, exactly like a full driver queue.
void load_sch_plug() {
  sh("modprobe sch_plug 2>/dev/null || insmod /usr/lib/uml/modules/$(uname -r)/kernel/net/sched/"
     "sch_plug.ko 2>/dev/null || grep -q '^sch_plug ' /proc/modules");
}

TEST(SocketCanTransport, EnobufsIsRetriedOnATimerWhileThePeriodicValueIsReplaced) {
  load_sch_plug();
  sh("tc qdisc add dev vcan0 root plug limit 64");
  boost::asio::io_context io;
  Listener peer(io);
  SocketCanTransport t(io.get_executor(), config(), {});
  t.start();

  const canid_t periodic = 0x500;
  t.send(frame(periodic, 1), TxClass::periodic);
  for (std::uint8_t a = 1; a <= 3; ++a)
    t.send(frame(0x540, a), TxClass::must_deliver);
  EXPECT_EQ(t.counters().sent, 4u);
  EXPECT_EQ(t.counters().enobufs, 0u);
  EXPECT_EQ(t.send(frame(0x540, 4), TxClass::must_deliver), PushResult::queued);
  EXPECT_EQ(t.counters().enobufs, 1u);  // the qdisc is full
  for (int v = 2; v <= 50; ++v)
    t.send(frame(periodic, static_cast<std::uint8_t>(v)), TxClass::periodic);
  t.send(frame(0x540, 5), TxClass::must_deliver);
  t.send(frame(0x540, 6), TxClass::must_deliver);
  EXPECT_EQ(t.queued(), 4u);  // ack 4, the periodic frame (value 50), acks 5 and 6

  // The retry timer keeps trying while the qdisc stays plugged.
  EXPECT_TRUE(run_until(io, [&] { return t.counters().enobufs >= 3; }));
  EXPECT_EQ(t.counters().sent, 4u);

  sh("tc qdisc change dev vcan0 root plug release_indefinite");
  EXPECT_TRUE(run_until(io, [&] { return t.queued() == 0; }));

  const TransportCounters c = t.counters();
  EXPECT_EQ(c.sent, 8u);
  EXPECT_EQ(t.queued(), 0u);
  EXPECT_EQ(c.queue.replaced, 48u);
  EXPECT_EQ(c.queue.evicted, 0u);
  EXPECT_EQ(c.queue.refused_must_deliver, 0u);
  EXPECT_EQ(c.must_deliver_failed, 0u);
  EXPECT_EQ(c.frames_not_sent(), 48u);
  EXPECT_EQ(t.bus_state(), BusState::active);

  std::vector<std::pair<canid_t, int>> seen;
  for (const can_frame& f : peer.drain())
    seen.emplace_back(f.can_id, f.data[0]);
  const std::vector<std::pair<canid_t, int>> expected = {{periodic, 1}, {0x540, 1}, {0x540, 2},
                                                         {0x540, 3},    {0x540, 4}, {periodic, 50},
                                                         {0x540, 5},    {0x540, 6}};
  EXPECT_EQ(seen, expected);
  sh("tc qdisc del dev vcan0 root");
}

// drain() is what the gateway calls at exit: it must wait while frames are held back by a
// full queue (here a plugged qdisc), report 0 once they are out, and give up at its limit
// reporting what is left.
TEST(SocketCanTransport, DrainWaitsForQueuedFramesAndReportsWhatIsLeftAtItsLimit) {
  load_sch_plug();
  sh("tc qdisc add dev vcan0 root plug limit 64");
  boost::asio::io_context io;
  Listener peer(io);
  {
    SocketCanTransport t(io.get_executor(), config(), {});
    t.start();
    for (std::uint8_t a = 1; a <= 7; ++a)
      t.send(frame(0x540, a), TxClass::must_deliver);
    EXPECT_EQ(t.queued(), 3u);  // four fill the qdisc

    std::optional<std::size_t> left;
    const auto began = std::chrono::steady_clock::now();
    t.drain(std::chrono::seconds(5), [&](std::size_t n) { left = n; });
    // Still plugged: drain must not report while frames wait.
    run_until(
        io, [&] { return left.has_value(); }, 300ms);
    EXPECT_FALSE(left.has_value());
    sh("tc qdisc change dev vcan0 root plug release_indefinite");
    EXPECT_TRUE(run_until(io, [&] { return left.has_value(); }));
    EXPECT_EQ(left, std::optional<std::size_t>(0));
    EXPECT_GE(std::chrono::steady_clock::now() - began, 300ms);
    std::vector<int> seen;
    EXPECT_TRUE(run_until(io, [&] {
      for (const can_frame& f : peer.drain())
        seen.push_back(f.data[0]);
      return seen.size() >= 7u;
    }));
    EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
    t.stop();
  }
  sh("tc qdisc del dev vcan0 root");

  // Plugged for good: drain gives up at its limit and says how many frames are left.
  sh("tc qdisc add dev vcan0 root plug limit 64");
  {
    SocketCanTransport t(io.get_executor(), config(), {});
    t.start();
    for (std::uint8_t a = 1; a <= 6; ++a)
      t.send(frame(0x540, a), TxClass::must_deliver);
    std::optional<std::size_t> left;
    const auto began = std::chrono::steady_clock::now();
    t.drain(200ms, [&](std::size_t n) { left = n; });
    EXPECT_TRUE(run_until(io, [&] { return left.has_value(); }));
    EXPECT_GE(std::chrono::steady_clock::now() - began, 200ms);
    EXPECT_EQ(left, std::optional<std::size_t>(2));

    // A drain pending when the transport stops reports at once, with what it drops.
    std::optional<std::size_t> again;
    t.drain(std::chrono::seconds(30), [&](std::size_t n) { again = n; });
    t.stop();
    EXPECT_TRUE(run_until(
        io, [&] { return again.has_value(); }, 1s));
    EXPECT_EQ(again, std::optional<std::size_t>(2));
  }
  sh("tc qdisc del dev vcan0 root");
}

// A sender pushing one periodic frame every 10 ms, as the gateway does.
class PeriodicSender {
 public:
  PeriodicSender(boost::asio::io_context& io, SocketCanTransport& t) : timer_(io), t_(t) { tick(); }
  std::uint8_t last_sent() const { return value_; }

 private:
  void tick() {
    value_ = next_counter(value_);
    t_.send(encode(CompassHeadingMsg{100.0, 0.0, 0.0, HeadingReference::magnetic, true,
                                     SensorState::ok, value_},
                   default_scheme(false)),
            TxClass::periodic);
    timer_.expires_after(10ms);
    timer_.async_wait([this](boost::system::error_code ec) {
      if (!ec) tick();
    });
  }
  boost::asio::steady_timer timer_;
  SocketCanTransport& t_;
  std::uint8_t value_ = 0;
};

std::vector<std::uint8_t> heading_counters(const std::vector<can_frame>& frames) {
  std::vector<std::uint8_t> out;
  for (const can_frame& f : frames) {
    if (const auto m = decode<CompassHeadingMsg>(f, default_scheme(false)))
      out.push_back(m->counter);
  }
  return out;
}

bool has_ack(const std::vector<can_frame>& frames, std::uint8_t sequence) {
  return std::any_of(frames.begin(), frames.end(), [&](const can_frame& f) {
    const auto a = decode<GatewayCommandAckMsg>(f, default_scheme(false));
    return a && a->sequence == sequence;
  });
}

TEST(SocketCanTransport, InterfaceDownAndUpWhileSending) {
  boost::asio::io_context io;
  Listener peer(io);
  std::vector<BusState> changes;
  SocketCanTransport t(io.get_executor(), config(), {}, [&](BusState s) { changes.push_back(s); });
  t.start();
  PeriodicSender sender(io, t);
  std::vector<can_frame> before;
  EXPECT_TRUE(run_until(io, [&] {
    for (const can_frame& f : peer.drain())
      before.push_back(f);
    return heading_counters(before).size() >= 5;
  }));

  sh("ip link set vcan0 down");
  EXPECT_TRUE(run_until(io, [&] { return t.bus_state() == BusState::down; }));
  EXPECT_EQ(t.link(), LinkState::down);
  EXPECT_GE(t.counters().link_down_events, 1u);
  // The sender keeps going; its frame replaces itself in the queue instead of piling up.
  const auto replaced_at_down = t.counters().queue.replaced;
  EXPECT_TRUE(run_until(io, [&] { return t.counters().queue.replaced >= replaced_at_down + 10; }));
  EXPECT_LE(t.queued(), 1u);
  EXPECT_EQ(t.bus_state(), BusState::down);
  t.send(encode(GatewayCommandAckMsg{Opcode::request_status, 42, CommandResult::ok},
                default_scheme(false)),
         TxClass::must_deliver);
  peer.drain();  // discard what arrived before the outage (and the socket's ENETDOWN)

  sh("ip link set vcan0 up");
  std::vector<can_frame> after;
  const auto ack_arrived = [&] { return has_ack(after, 42); };
  EXPECT_TRUE(run_until(io, [&] {
    for (const can_frame& f : peer.drain())
      after.push_back(f);
    return heading_counters(after).size() >= 10 && ack_arrived();
  })) << "sending resumed, and the ack queued while down was delivered";
  EXPECT_EQ(t.bus_state(), BusState::active);
  EXPECT_EQ(t.link(), LinkState::up);
  EXPECT_EQ(t.counters().reopens, 0u);  // ENETDOWN keeps the socket
  EXPECT_EQ(t.counters().must_deliver_failed, 0u);
  ASSERT_GE(changes.size(), 2u);
  EXPECT_EQ(changes[changes.size() - 2], BusState::down);
  EXPECT_EQ(changes.back(), BusState::active);
}

TEST(SocketCanTransport, InterfaceDeletedAndRecreatedWhileSending) {
  boost::asio::io_context io;
  Listener peer(io);
  int received = 0;
  SocketCanTransport t(io.get_executor(), config({{0x123, CAN_SFF_MASK | CAN_EFF_FLAG}}),
                       [&](const ReceivedFrame&) { ++received; });
  t.start();
  PeriodicSender sender(io, t);
  peer.send(frame(0x123, 1));
  std::vector<can_frame> before;
  EXPECT_TRUE(run_until(io, [&] {
    for (const can_frame& f : peer.drain())
      before.push_back(f);
    return heading_counters(before).size() >= 5 && received == 1;
  }));

  sh("ip link del vcan0");
  EXPECT_TRUE(run_until(io, [&] { return t.counters().reopen_attempts >= 3; }))
      << "reopen is retried with backoff";
  EXPECT_EQ(t.bus_state(), BusState::down);
  EXPECT_EQ(t.link(), LinkState::gone);
  EXPECT_GE(t.counters().device_gone_events, 1u);
  EXPECT_EQ(t.counters().reopens, 0u);
  t.send(encode(GatewayCommandAckMsg{Opcode::commit_calibration, 7, CommandResult::ok},
                default_scheme(false)),
         TxClass::must_deliver);

  // Recreated but still down: the transport reopens and waits for the link.
  sh("ip link add dev vcan0 type vcan");
  EXPECT_TRUE(run_until(io, [&] { return t.counters().reopens == 1; }));
  EXPECT_EQ(t.link(), LinkState::down);
  EXPECT_EQ(t.bus_state(), BusState::down);

  sh("ip link set up vcan0");
  peer.reopen();  // the old listener socket was unbound with the old interface
  std::vector<can_frame> after;
  const auto ack_arrived = [&] { return has_ack(after, 7); };
  EXPECT_TRUE(run_until(io, [&] {
    for (const can_frame& f : peer.drain())
      after.push_back(f);
    return heading_counters(after).size() >= 10 && ack_arrived();
  })) << "sending resumed on the new interface, with the ack queued while it was gone";
  EXPECT_EQ(t.link(), LinkState::up);
  EXPECT_EQ(t.bus_state(), BusState::active);
  EXPECT_EQ(t.counters().reopens, 1u);
  EXPECT_EQ(t.counters().must_deliver_failed, 0u);

  // The reopened socket has its filters again and receives.
  peer.send(frame(0x124, 2));
  peer.send(frame(0x123, 2));
  EXPECT_TRUE(run_until(io, [&] { return received == 2; }));
  io.restart();
  io.run_for(50ms);
  EXPECT_EQ(received, 2);
}

}  // namespace
