#include "can/socket_can_transport.hpp"

#include <cerrno>
#include <cstring>
#include <optional>
#include <system_error>
#include <time.h>

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include "can/link_query.hpp"
#include "can/raw_protocol.hpp"

namespace cgw::can {
namespace {

std::error_code last_errno() noexcept {
  return {errno, std::generic_category()};
}
std::error_code to_std(const boost::system::error_code& ec) noexcept {
  return {ec.value(), std::generic_category()};
}

// How long start() waits for the interface's first report (the kernel answers inside the send;
// this only bounds a pathological case).
constexpr std::chrono::milliseconds kFirstReportWait{200};

// Control messages of one recvmsg, walked by hand: the CMSG_* macros are C casts (-Werror).
template <class F>
void for_each_cmsg(const msghdr& msg, F&& f) {
  const auto* p = static_cast<const unsigned char*>(msg.msg_control);
  std::size_t left = msg.msg_controllen;
  while (left >= sizeof(cmsghdr)) {
    cmsghdr h;
    std::memcpy(&h, p, sizeof h);
    if (h.cmsg_len < sizeof(cmsghdr) || h.cmsg_len > left) return;
    const std::size_t header =
        (sizeof(cmsghdr) + sizeof(std::size_t) - 1) & ~(sizeof(std::size_t) - 1);
    f(h, p + header, h.cmsg_len - header);
    const std::size_t step = (h.cmsg_len + sizeof(std::size_t) - 1) & ~(sizeof(std::size_t) - 1);
    if (step >= left) return;
    p += step;
    left -= step;
  }
}

}  // namespace

class SocketCanTransport::Impl final : public CanPort, public std::enable_shared_from_this<Impl> {
 public:
  Impl(boost::asio::any_io_executor ex, TransportConfig config, FrameHandler on_frame,
       BusStateHandler on_bus_state)
      : config_(std::move(config)),
        on_frame_(std::move(on_frame)),
        on_bus_state_(std::move(on_bus_state)),
        socket_(ex),
        timer_(ex),
        query_timer_(ex),
        drain_timer_(ex),
        link_query_(ex),
        core_(config_.tx_capacity, config_.timings) {}

  void start() {
    std::error_code ec = open_and_bind();
    if (ec) {
      socket_.close();
      throw std::system_error(ec, "CAN interface '" + config_.interface + "'");
    }
    stopped_ = false;
    // on_bus_state reports changes from Active, the state everyone assumes before start().
    last_state_ = BusState::active;
    ++link_query_generation_;
    // Without a netlink socket (refused by a sandbox, say) the queries fail and are counted;
    // the bus state is then the link's alone. Not a reason to refuse to start.
    (void)link_query_.open();
    // The interface's first report, synchronously: the gateway logs at start where its bus
    // state comes from.
    const auto now = TransportClock::now();
    core_.query_interface_soon(now);
    core_.service(*this, now);
    if (core_.interface_query_in_flight() && link_query_.wait_readable(kFirstReportWait)) {
      read_link_replies(TransportClock::now());
    }
    arm_receive();
    arm_link_query_wait();
    // Timers and the first bus-state report from the executor, not from inside start().
    boost::asio::post(socket_.get_executor(), [self = shared_from_this(), gen = generation_] {
      if (!self->stopped_ && gen == self->generation_) self->service();
    });
  }

  void stop() noexcept {
    stopped_ = true;
    ++generation_;
    ++link_query_generation_;
    boost::system::error_code ignored;
    timer_.cancel();
    query_timer_.cancel();
    timer_armed_ = false;
    query_timer_armed_ = false;
    drain_timer_.cancel();
    socket_.close(ignored);
    link_query_.close();
  }

  void drain(std::chrono::milliseconds limit, std::function<void(std::size_t)> done) {
    drain_deadline_ = std::chrono::steady_clock::now() + limit;
    drain_done_ = std::move(done);
    poll_drain();
  }

  PushResult send(const can_frame& f, TxClass cls) noexcept {
    const PushResult r = core_.push(f, cls);
    if (!stopped_) service();
    return r;
  }

  const TransportCore& core() const noexcept { return core_; }

  // ---- CanPort ---------------------------------------------------------------------------
  std::error_code write(const can_frame& f) noexcept override {
    const ssize_t n = ::send(socket_.native_handle(), &f, sizeof f, MSG_DONTWAIT);
    if (n < 0) return last_errno();
    if (static_cast<std::size_t>(n) != sizeof f) return std::make_error_code(std::errc::io_error);
    return {};
  }

  LinkState probe_link() noexcept override {
    const unsigned index = ::if_nametoindex(config_.interface.c_str());
    if (index == 0 || static_cast<int>(index) != bound_index_) return LinkState::gone;
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, config_.interface.c_str(), IFNAMSIZ - 1);
    if (::ioctl(socket_.native_handle(), SIOCGIFFLAGS, &ifr) != 0) return LinkState::gone;
    return (ifr.ifr_flags & IFF_UP) != 0 ? LinkState::up : LinkState::down;
  }

  std::error_code request_interface_report() noexcept override {
    return link_query_.send_request(bound_index_);
  }

  std::error_code reopen() noexcept override {
    ++generation_;  // handlers of the old socket must not touch the new one
    waiting_write_ = false;
    boost::system::error_code ignored;
    socket_.close(ignored);
    const std::error_code ec = open_and_bind();
    if (ec) {
      socket_.close(ignored);
      return ec;
    }
    arm_receive();
    return {};
  }

 private:
  std::error_code open_and_bind() noexcept {
    boost::system::error_code ec;
    socket_.open(RawProtocol{}, ec);
    if (!ec) socket_.set_option(ReceiveFilters(config_.filters), ec);
    if (!ec) socket_.set_option(ErrorFilter(config_.error_mask), ec);
    if (!ec) socket_.set_option(Loopback(config_.loopback), ec);
    if (!ec) socket_.set_option(ReceiveOwnMessages(config_.receive_own), ec);
    if (!ec) socket_.set_option(KernelTimestamps(true), ec);
    if (!ec) socket_.set_option(ReceiveQueueOverflowCount(true), ec);
    if (!ec) socket_.non_blocking(true, ec);
    if (ec) return to_std(ec);
    std::error_code sec;
    const int index = interface_index(config_.interface, sec);
    if (sec) return sec;
    socket_.bind(RawEndpoint(index), ec);
    if (ec) return to_std(ec);
    bound_index_ = index;
    return {};
  }

  void arm_receive() {
    socket_.async_wait(RawProtocol::socket::wait_read,
                       [self = shared_from_this(), gen = generation_](
                           boost::system::error_code ec) { self->on_readable(ec, gen); });
  }

  void on_readable(boost::system::error_code ec, std::uint64_t gen) {
    if (stopped_ || gen != generation_) return;
    if (ec) {
      core_.on_receive_error(to_std(ec), TransportClock::now());
      service();
      return;
    }
    // Drain a bounded batch, then yield to the other handlers.
    for (int i = 0; i < 64; ++i) {
      ReceivedFrame rf;
      const std::error_code rec = receive_one(rf);
      if (rec == std::errc::resource_unavailable_try_again ||
          rec == std::errc::operation_would_block) {
        break;
      }
      if (rec) {
        core_.on_receive_error(rec, TransportClock::now());
        if (core_.link() == LinkState::gone) {
          service();  // the socket is unbound: reopen will arm a receive on the new one
          return;
        }
        continue;
      }
      if ((rf.frame.can_id & CAN_ERR_FLAG) != 0) {
        core_.on_error_frame(rf.frame, TransportClock::now());
        continue;
      }
      core_.on_frame_received();
      if (on_frame_) on_frame_(rf);
      if (stopped_ || gen != generation_) return;  // the handler stopped or restarted us
    }
    arm_receive();
    service();
  }

  std::error_code receive_one(ReceivedFrame& out) noexcept {
    iovec iov{&out.frame, sizeof out.frame};
    alignas(cmsghdr) unsigned char control[256];
    sockaddr_can addr{};
    msghdr msg{};
    msg.msg_name = &addr;
    msg.msg_namelen = sizeof addr;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(socket_.native_handle(), &msg, MSG_DONTWAIT);
    if (n < 0) return last_errno();
    if (static_cast<std::size_t>(n) != sizeof out.frame) {
      return std::make_error_code(std::errc::message_size);
    }
    for_each_cmsg(msg, [&](const cmsghdr& h, const unsigned char* data, std::size_t len) {
      if (h.cmsg_level != SOL_SOCKET) return;
      if (h.cmsg_type == SCM_TIMESTAMPNS && len >= sizeof(timespec)) {
        timespec ts;
        std::memcpy(&ts, data, sizeof ts);
        out.kernel_time = std::chrono::system_clock::time_point(
            std::chrono::duration_cast<std::chrono::system_clock::duration>(
                std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec)));
      } else if (h.cmsg_type == SO_RXQ_OVFL && len >= sizeof(std::uint32_t)) {
        std::uint32_t dropped;
        std::memcpy(&dropped, data, sizeof dropped);
        core_.on_rx_queue_overflow(dropped);
      }
    });
    out.own_echo = (msg.msg_flags & MSG_CONFIRM) != 0;
    out.from_local_host = (msg.msg_flags & MSG_DONTROUTE) != 0;
    return {};
  }

  void arm_link_query_wait() {
    if (!link_query_.is_open()) return;
    link_query_.async_wait(
        [self = shared_from_this(), gen = link_query_generation_](boost::system::error_code ec) {
          if (self->stopped_ || gen != self->link_query_generation_ || ec) return;
          self->read_link_replies(TransportClock::now());
          self->arm_link_query_wait();
          self->service();
        });
  }

  void read_link_replies(TransportClock::time_point now) {
    // Only answers to our own requests arrive here (no multicast groups): a few at most.
    for (int i = 0; i < 8; ++i) {
      const std::optional<LinkReply> r = link_query_.receive();
      if (!r) return;
      switch (r->kind) {
        case LinkReplyKind::report:
          core_.on_interface_report(r->report, now);
          break;
        case LinkReplyKind::error:
          core_.on_interface_query_failed({r->error, std::generic_category()}, now);
          break;
        case LinkReplyKind::malformed:
          core_.on_interface_query_failed(std::make_error_code(std::errc::bad_message), now);
          break;
        case LinkReplyKind::unrelated:
          break;
      }
    }
  }

  // Let the core act, then arrange the wakeup it asks for and report a changed bus state.
  void service() {
    if (stopped_) return;
    const Wakeup w = core_.service(*this, TransportClock::now());
    switch (w.kind) {
      case Wakeup::Kind::idle:
        break;
      case Wakeup::Kind::at_time:
        arm_timer(w.at);
        break;
      case Wakeup::Kind::when_writable:
        arm_writable();
        break;
    }
    if (const auto at = core_.next_interface_query_at()) arm_query_timer(*at);
    const BusState s = core_.bus_state();
    if (s != last_state_) {
      last_state_ = s;
      if (on_bus_state_) on_bus_state_(s);
    }
  }

  void arm_timer(TransportClock::time_point at) {
    if (timer_armed_ && timer_at_ == at) return;
    timer_armed_ = true;
    timer_at_ = at;
    timer_.expires_at(at);  // cancels a pending wait: its handler sees operation_aborted
    timer_.async_wait([self = shared_from_this()](boost::system::error_code ec) {
      if (ec == boost::asio::error::operation_aborted || self->stopped_) return;
      self->timer_armed_ = false;
      self->service();
    });
  }

  void arm_query_timer(TransportClock::time_point at) {
    if (query_timer_armed_ && query_timer_at_ == at) return;
    query_timer_armed_ = true;
    query_timer_at_ = at;
    query_timer_.expires_at(at);
    query_timer_.async_wait([self = shared_from_this()](boost::system::error_code ec) {
      if (ec == boost::asio::error::operation_aborted || self->stopped_) return;
      self->query_timer_armed_ = false;
      self->service();
    });
  }

  // Polled rather than signalled by the core: draining happens once, at exit, and a 5 ms poll
  // keeps the send path free of a hook used nowhere else.
  void poll_drain() {
    const std::size_t left = core_.queued();
    if (stopped_ || left == 0 || std::chrono::steady_clock::now() >= drain_deadline_) {
      auto done = std::move(drain_done_);
      drain_done_ = nullptr;
      boost::asio::post(socket_.get_executor(), [done = std::move(done), left] {
        if (done) done(left);
      });
      return;
    }
    drain_timer_.expires_after(std::chrono::milliseconds(5));
    drain_timer_.async_wait([self = shared_from_this()](boost::system::error_code ec) {
      if (ec == boost::asio::error::operation_aborted && !self->drain_done_) return;
      self->poll_drain();
    });
  }

  void arm_writable() {
    if (waiting_write_) return;
    waiting_write_ = true;
    socket_.async_wait(RawProtocol::socket::wait_write,
                       [self = shared_from_this(), gen = generation_](boost::system::error_code) {
                         if (self->stopped_ || gen != self->generation_) return;
                         self->waiting_write_ = false;
                         self->core_.on_writable();
                         self->service();
                       });
  }

  TransportConfig config_;
  FrameHandler on_frame_;
  BusStateHandler on_bus_state_;
  RawProtocol::socket socket_;
  boost::asio::steady_timer timer_;
  boost::asio::steady_timer query_timer_;
  boost::asio::steady_timer drain_timer_;
  std::chrono::steady_clock::time_point drain_deadline_{};
  std::function<void(std::size_t)> drain_done_;
  LinkQuery link_query_;
  std::uint64_t link_query_generation_ = 0;
  TransportCore core_;
  int bound_index_ = 0;
  std::uint64_t generation_ = 0;
  bool stopped_ = true;
  bool waiting_write_ = false;
  bool timer_armed_ = false;
  TransportClock::time_point timer_at_{};
  bool query_timer_armed_ = false;
  TransportClock::time_point query_timer_at_{};
  BusState last_state_ = BusState::active;
};

SocketCanTransport::SocketCanTransport(boost::asio::any_io_executor ex, TransportConfig config,
                                       FrameHandler on_frame, BusStateHandler on_bus_state)
    : impl_(std::make_shared<Impl>(std::move(ex), std::move(config), std::move(on_frame),
                                   std::move(on_bus_state))) {}

SocketCanTransport::~SocketCanTransport() {
  impl_->stop();
}

void SocketCanTransport::start() {
  impl_->start();
}
void SocketCanTransport::stop() noexcept {
  impl_->stop();
}
void SocketCanTransport::drain(std::chrono::milliseconds limit,
                               std::function<void(std::size_t left)> done) {
  impl_->drain(limit, std::move(done));
}
PushResult SocketCanTransport::send(const can_frame& f, TxClass cls) noexcept {
  return impl_->send(f, cls);
}
BusState SocketCanTransport::bus_state() const noexcept {
  return impl_->core().bus_state();
}
BusStateSource SocketCanTransport::bus_state_source() const noexcept {
  return impl_->core().bus_state_source();
}
std::optional<InterfaceReport> SocketCanTransport::interface_report() const noexcept {
  return impl_->core().interface_report();
}
LinkState SocketCanTransport::link() const noexcept {
  return impl_->core().link();
}
TransportCounters SocketCanTransport::counters() const noexcept {
  return impl_->core().counters();
}
std::size_t SocketCanTransport::queued() const noexcept {
  return impl_->core().queued();
}

}  // namespace cgw::can
