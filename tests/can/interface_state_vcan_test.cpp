// The bus state from a real CAN controller driver, inside User-Mode Linux: slcan (a can-dev
// driver since Linux 6.0, in the UML kernel's modules) on a pty. Its controller state is set
// through the pty with slcan's state message ("sXrrrttt": X = a/w/p/b, then the rx and tx error
// counters), as a serial CAN adapter would send it; the driver then reports that state over
// rtnetlink (IFLA_CAN_STATE) and sends its own error frame. The transport must follow the
// interface's state (prompted by the driver's error frame), and must not follow error frames
// that another local socket injects on the same interface.
//
// Always under UML (tests/can/CMakeLists.txt): the driver registers its interface in the initial
// network namespace, which a direct-mode run (unshare -n) cannot see.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <pty.h>
#include <string>
#include <termios.h>
#include <unistd.h>
#include <vector>

#include <boost/asio/buffer.hpp>
#include <boost/asio/io_context.hpp>
#include <gtest/gtest.h>

#include <linux/can/error.h>
#include <linux/tty.h>
#include <net/if.h>
#include <sys/ioctl.h>

#include "can/link_query.hpp"
#include "can/raw_protocol.hpp"
#include "can/socket_can_transport.hpp"

namespace {

using namespace cgw::can;
using namespace std::chrono_literals;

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

int sh(const std::string& cmd) {
  return std::system(cmd.c_str());
}

// An slcan interface on a pty: the test holds the adapter's end (the pty master).
class SlcanAdapter {
 public:
  SlcanAdapter() {
    if (sh("grep -q '^slcan ' /proc/modules || modprobe slcan 2>/dev/null || insmod "
           "/usr/lib/uml/modules/$(uname -r)/kernel/drivers/net/can/slcan/slcan.ko") != 0) {
      ADD_FAILURE() << "cannot load slcan.ko";
      return;
    }
    if (::openpty(&master_, &slave_, nullptr, nullptr, nullptr) != 0) {
      ADD_FAILURE() << "openpty failed";
      return;
    }
    termios t{};
    ::tcgetattr(slave_, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(slave_, TCSANOW, &t);
    int ldisc = N_SLCAN;
    if (::ioctl(slave_, TIOCSETD, &ldisc) != 0) {
      ADD_FAILURE() << "TIOCSETD N_SLCAN failed";
      return;
    }
    char name[IFNAMSIZ] = {};
    if (::ioctl(slave_, SIOCGIFNAME, name) != 0) {
      ADD_FAILURE() << "SIOCGIFNAME failed";
      return;
    }
    name_ = name;
    // No bitrate: slcan then opens without talking to the adapter.
    if (sh("ip link set " + name_ + " up") != 0) ADD_FAILURE() << "ip link set up failed";
    ::fcntl(master_, F_SETFL, O_NONBLOCK);
  }
  ~SlcanAdapter() {
    // Closing the line discipline's tty unregisters the interface.
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
  }
  SlcanAdapter(const SlcanAdapter&) = delete;
  SlcanAdapter& operator=(const SlcanAdapter&) = delete;

  const std::string& name() const { return name_; }

  // What the adapter's controller reports: 'a'ctive, 'w'arning, 'p'assive, 'b'us-off.
  void report_state(char state, unsigned rx, unsigned tx) {
    char msg[16];
    const int n = std::snprintf(msg, sizeof msg, "s%c%03u%03u\r", state, rx, tx);
    ASSERT_EQ(::write(master_, msg, static_cast<std::size_t>(n)), n);
  }
  // Discards what the driver wrote to the adapter (frames we sent), so the pty never fills.
  void drain() {
    char buf[512];
    while (::read(master_, buf, sizeof buf) > 0) {
    }
  }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string name_;
};

TransportConfig config(const std::string& iface) {
  TransportConfig c;
  c.interface = iface;
  c.tx_capacity = 8;
  return c;
}

TEST(InterfaceState, TheControllerStateOfARealCanDriverIsTheBusState) {
  SlcanAdapter adapter;
  ASSERT_FALSE(adapter.name().empty());
  boost::asio::io_context io;
  std::vector<BusState> changes;
  SocketCanTransport t(io.get_executor(), config(adapter.name()), {},
                       [&](BusState s) { changes.push_back(s); });
  t.start();
  EXPECT_EQ(t.bus_state_source(), BusStateSource::interface);
  ASSERT_TRUE(t.interface_report());
  EXPECT_EQ(t.interface_report()->kind(), "can");
  EXPECT_EQ(t.interface_report()->can_state, CanState::error_active);
  EXPECT_EQ(t.interface_report()->error_counters, std::nullopt);  // slcan cannot read them
  EXPECT_EQ(t.bus_state(), BusState::active);

  const struct {
    char slcan;
    unsigned rx, tx;
    BusState expected;
  } steps[] = {
      {'w', 0, 100, BusState::warning},
      {'p', 0, 130, BusState::passive},
      {'b', 0, 255, BusState::bus_off},
      {'a', 0, 0, BusState::active},
  };
  for (const auto& s : steps) {
    SCOPED_TRACE(s.slcan);
    const auto error_frames = t.counters().error_frames;
    const auto began = std::chrono::steady_clock::now();
    adapter.report_state(s.slcan, s.rx, s.tx);
    // The driver's own error frame makes the transport ask at once (within the 100 ms gap),
    // well before the 1 s poll.
    EXPECT_TRUE(run_until(io, [&] { return t.bus_state() == s.expected; }));
    EXPECT_LT(std::chrono::steady_clock::now() - began, 900ms);
    EXPECT_GT(t.counters().error_frames, error_frames);
  }
  EXPECT_EQ(changes, (std::vector<BusState>{BusState::warning, BusState::passive, BusState::bus_off,
                                            BusState::active}));
  const TransportCounters c = t.counters();
  EXPECT_GE(c.interface_requeries_on_hint, 4u);
  EXPECT_EQ(c.interface_query_failures, 0u);
  EXPECT_EQ(t.bus_state_source(), BusStateSource::interface);

  // Down: the controller is stopped; up again: error active.
  ASSERT_EQ(sh("ip link set " + adapter.name() + " down"), 0);
  EXPECT_TRUE(run_until(io, [&] { return t.bus_state() == BusState::down; }));
  ASSERT_EQ(sh("ip link set " + adapter.name() + " up"), 0);
  EXPECT_TRUE(run_until(io, [&] {
    return t.bus_state() == BusState::active && t.interface_report() &&
           t.interface_report()->can_state == CanState::error_active;
  }));
  t.stop();
}

// The same bug as on vcan, on an interface that does report its state: a second socket injects
// error frames claiming error-passive and bus-off. They arrive (and are counted, and make the
// transport ask), but the controller says error-active, and that is the bus state.
TEST(InterfaceState, OnARealDriverTheInterfaceStateWinsOverInjectedErrorFrames) {
  SlcanAdapter adapter;
  ASSERT_FALSE(adapter.name().empty());
  boost::asio::io_context io;
  std::vector<BusState> changes;
  SocketCanTransport t(io.get_executor(), config(adapter.name()), {},
                       [&](BusState s) { changes.push_back(s); });
  t.start();
  ASSERT_EQ(t.bus_state_source(), BusStateSource::interface);

  RawProtocol::socket injector(io, RawProtocol{});
  std::error_code ec;
  injector.bind(RawEndpoint(interface_index(adapter.name(), ec)));
  ASSERT_FALSE(ec);
  for (const auto& [classes, crtl] :
       {std::pair<canid_t, std::uint8_t>{CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE},
        {CAN_ERR_BUSOFF, 0},
        {CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING}}) {
    can_frame e{};
    e.can_id = CAN_ERR_FLAG | classes;
    e.len = CAN_ERR_DLC;
    e.data[1] = crtl;
    const auto before = t.counters();
    injector.send(boost::asio::buffer(&e, sizeof e));
    EXPECT_TRUE(run_until(io, [&] {
      const TransportCounters now = t.counters();
      // Counted, and answered by a fresh report of the interface.
      return now.error_frames > before.error_frames &&
             now.interface_reports > before.interface_reports;
    }));
    adapter.drain();
    EXPECT_EQ(t.bus_state(), BusState::active);
  }
  EXPECT_TRUE(changes.empty());
  EXPECT_EQ(t.counters().error_frames, 3u);
  EXPECT_GE(t.counters().interface_requeries_on_hint, 1u);
  t.stop();
}

}  // namespace
