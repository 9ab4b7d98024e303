#include "can/socket_can_transport.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <optional>
#include <system_error>
#include <time.h>

#include <boost/asio/post.hpp>
#include <boost/asio/socket_base.hpp>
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

// Receive batching: one recvmmsg takes up to kBatch frames; one readiness handles at most
// kFramesPerTurn, then yields to the other handlers (a flood must not starve the timers and the
// serial port).
constexpr unsigned kBatch = 32;
constexpr unsigned kFramesPerTurn = 64;
// Per frame: SCM_TIMESTAMPNS (CMSG_SPACE(16) = 32) and SO_RXQ_OVFL (CMSG_SPACE(4) = 24), with
// room to spare; a cut control area (MSG_CTRUNC) only loses those two values, never the frame.
constexpr std::size_t kControlBytes = 64;
// How long start() waits for the interface's first report (the kernel answers inside the send;
// this only bounds a pathological case).
constexpr std::chrono::milliseconds kFirstReportWait{200};

// Control messages of one received message, walked by hand: the CMSG_* macros are C casts
// (-Werror).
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
        core_(config_.tx_capacity, config_.timings) {
    for (unsigned i = 0; i < kBatch; ++i) {
      rx_iov_[i] = iovec{&rx_frames_[i], sizeof(can_frame)};
    }
  }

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

  std::size_t send(std::span<const TxFrame> frames, TransportClock::time_point now) noexcept {
    std::size_t refused = 0;
    for (const TxFrame& f : frames)
      if (core_.push(f.frame, f.cls) == PushResult::refused) ++refused;
    if (!stopped_ && !frames.empty()) service(now);
    return refused;
  }

  const TransportCore& core() const noexcept { return core_; }
  TransportClock::time_point receive_time() const noexcept { return receive_time_; }

  // ---- CanPort ---------------------------------------------------------------------------
  std::error_code write(const can_frame& f) noexcept override {
    const ssize_t n = ::send(socket_.native_handle(), &f, sizeof f, MSG_DONTWAIT);
    if (n < 0) return last_errno();
    if (static_cast<std::size_t>(n) != sizeof f) return std::make_error_code(std::errc::io_error);
    return {};
  }

  // One sendmmsg for the whole run. It reports an error only when the first message fails; after
  // a partial send the error is lost, so the rest is tried again to learn it (or send it).
  BatchWriteResult write_batch(std::span<const TxFrame> frames) noexcept override {
    std::array<mmsghdr, TransportCore::kMaxBatch> msgs{};
    std::array<iovec, TransportCore::kMaxBatch> iov{};
    const std::size_t n = std::min(frames.size(), msgs.size());
    for (std::size_t i = 0; i < n; ++i) {
      // sendmmsg does not write through iov_base; the cast only drops const.
      iov[i].iov_base = const_cast<can_frame*>(&frames[i].frame);
      iov[i].iov_len = sizeof(can_frame);
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    BatchWriteResult r;
    while (r.sent < n) {
      const int k = ::sendmmsg(socket_.native_handle(), msgs.data() + r.sent,
                               static_cast<unsigned>(n - r.sent), MSG_DONTWAIT);
      if (k < 0) {
        r.error = last_errno();
        return r;
      }
      if (k == 0) {  // not documented to happen; never spin
        r.error = std::make_error_code(std::errc::io_error);
        return r;
      }
      r.sent += static_cast<std::size_t>(k);
    }
    return r;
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
    if (!ec && config_.receive_buffer_bytes > 0) {
      socket_.set_option(
          boost::asio::socket_base::receive_buffer_size(config_.receive_buffer_bytes), ec);
    }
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
    drain_receive_queue(gen);
  }

  // Up to kFramesPerTurn frames in batches of kBatch. A batch that comes back short means the
  // queue was empty: wait for readiness again. Stopping at the limit with frames left, the rest
  // is read from a posted handler instead, because the reactor is edge-triggered and would not
  // report the frames already queued again.
  void drain_receive_queue(std::uint64_t gen) {
    // One clock reading per turn: in UML a clock_gettime is a system call.
    const auto now = TransportClock::now();
    receive_time_ = now;
    unsigned handled = 0;
    unsigned errors = 0;
    bool maybe_more = true;
    while (maybe_more && handled < kFramesPerTurn) {
      const unsigned want = std::min(kBatch, kFramesPerTurn - handled);
      const int n = receive_batch(want);
      if (n < 0) {
        const std::error_code rec = last_errno();
        if (rec == std::errc::resource_unavailable_try_again ||
            rec == std::errc::operation_would_block) {
          maybe_more = false;
          break;
        }
        core_.on_receive_error(rec, now);
        if (core_.link() == LinkState::gone) {
          service();  // the socket is unbound: reopen will arm a receive on the new one
          return;
        }
        // The kernel reports a socket error (ENETDOWN) once, ahead of the frames still queued:
        // read on. An error that does not clear is left to the next readiness.
        if (++errors == 4) {
          maybe_more = false;
          break;
        }
        continue;
      }
      const auto count = static_cast<unsigned>(n);
      maybe_more = count == want;
      for (unsigned i = 0; i < count; ++i) {
        ++handled;
        if (!deliver(i, now)) continue;
        if (stopped_ || gen != generation_) return;  // the handler stopped or restarted us
      }
    }
    if (maybe_more) {
      boost::asio::post(socket_.get_executor(), [self = shared_from_this(), gen] {
        if (!self->stopped_ && gen == self->generation_) self->drain_receive_queue(gen);
      });
    } else {
      arm_receive();
    }
    service();
  }

  // One recvmmsg into the preallocated slots: the count, or -1 with errno.
  int receive_batch(unsigned want) noexcept {
    for (unsigned i = 0; i < want; ++i) {
      msghdr& h = rx_msgs_[i].msg_hdr;
      h = msghdr{};
      h.msg_iov = &rx_iov_[i];
      h.msg_iovlen = 1;
      h.msg_control = rx_control_[i].data();
      h.msg_controllen = kControlBytes;
      rx_msgs_[i].msg_len = 0;
    }
    core_.on_receive_call();
    return ::recvmmsg(socket_.native_handle(), rx_msgs_.data(), want, MSG_DONTWAIT, nullptr);
  }

  // Slot i of the last batch to the core and the frame handler; true when the handler ran.
  bool deliver(unsigned i, TransportClock::time_point now) {
    const msghdr& h = rx_msgs_[i].msg_hdr;
    if (rx_msgs_[i].msg_len != sizeof(can_frame) || (h.msg_flags & MSG_TRUNC) != 0) {
      // Not a classic frame (CAN FD is not enabled, so this is not expected): counted.
      core_.on_receive_error(std::make_error_code(std::errc::message_size), now);
      return false;
    }
    ReceivedFrame rf;
    rf.frame = rx_frames_[i];
    for_each_cmsg(h, [&](const cmsghdr& c, const unsigned char* data, std::size_t len) {
      if (c.cmsg_level != SOL_SOCKET) return;
      if (c.cmsg_type == SCM_TIMESTAMPNS && len >= sizeof(timespec)) {
        timespec ts;
        std::memcpy(&ts, data, sizeof ts);
        rf.kernel_time = std::chrono::system_clock::time_point(
            std::chrono::duration_cast<std::chrono::system_clock::duration>(
                std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec)));
      } else if (c.cmsg_type == SO_RXQ_OVFL && len >= sizeof(std::uint32_t)) {
        std::uint32_t dropped;
        std::memcpy(&dropped, data, sizeof dropped);
        core_.on_rx_queue_overflow(dropped);
      }
    });
    rf.own_echo = (h.msg_flags & MSG_CONFIRM) != 0;
    rf.from_local_host = (h.msg_flags & MSG_DONTROUTE) != 0;
    if ((rf.frame.can_id & CAN_ERR_FLAG) != 0) {
      core_.on_error_frame(rf.frame, now);
      return false;
    }
    core_.on_frame_received();
    if (on_frame_) on_frame_(rf);
    return true;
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
  void service() { service(TransportClock::now()); }
  void service(TransportClock::time_point now) {
    if (stopped_) return;
    const Wakeup w = core_.service(*this, now);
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
  // The receive batch, allocated once with the transport: nothing is allocated per frame.
  std::array<can_frame, kBatch> rx_frames_{};
  std::array<iovec, kBatch> rx_iov_{};
  std::array<mmsghdr, kBatch> rx_msgs_{};
  struct alignas(cmsghdr) ControlArea : std::array<unsigned char, kControlBytes> {};
  std::array<ControlArea, kBatch> rx_control_{};
  int bound_index_ = 0;
  std::uint64_t generation_ = 0;
  bool stopped_ = true;
  bool waiting_write_ = false;
  bool timer_armed_ = false;
  TransportClock::time_point timer_at_{};
  bool query_timer_armed_ = false;
  TransportClock::time_point query_timer_at_{};
  TransportClock::time_point receive_time_{};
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

std::size_t SocketCanTransport::send(std::span<const TxFrame> frames,
                                     TransportClock::time_point now) noexcept {
  return impl_->send(frames, now);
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
TransportClock::time_point SocketCanTransport::receive_time() const noexcept {
  return impl_->receive_time();
}
std::size_t SocketCanTransport::queued() const noexcept {
  return impl_->core().queued();
}

}  // namespace cgw::can
