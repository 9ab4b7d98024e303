#include "can/j1939/j1939_transport.hpp"

#include <cerrno>
#include <cstring>
#include <deque>
#include <system_error>
#include <unistd.h>

#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <linux/can.h>
#include <linux/can/j1939.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/time.h>

namespace cgw::can::j1939 {

namespace {

using namespace std::chrono_literals;
constexpr auto kRetryDelay = 5ms;

bool is_pdu1(std::uint32_t pgn) noexcept {
  return ((pgn >> 8) & 0xFF) < 240;
}

std::system_error sys_error(int err, const std::string& what) {
  return std::system_error(err, std::generic_category(), what);
}

}  // namespace

class J1939Transport::Impl : public std::enable_shared_from_this<Impl> {
 public:
  Impl(boost::asio::any_io_executor ex, J1939TransportConfig config, MessageHandler on_message)
      : config_(std::move(config)),
        on_message_(std::move(on_message)),
        sd_(ex),
        retry_(ex),
        drain_timer_(ex) {}

  void start() {
    ifindex_ = if_nametoindex(config_.interface.c_str());
    if (ifindex_ == 0) {
      throw sys_error(errno, "CAN interface '" + config_.interface + "'");
    }
    const int fd = ::socket(PF_CAN, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_J1939);
    if (fd < 0) {
      throw sys_error(errno,
                      "J1939 socket (is the can-j1939 kernel module loaded? modprobe can-j1939)");
    }
    sd_.assign(fd);
    const int one = 1;
    if (::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof one) < 0) {
      throw sys_error(errno, "J1939 socket: SO_BROADCAST");
    }
    if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) < 0) {
      throw sys_error(errno, "J1939 socket: SO_TIMESTAMP");
    }
    // The kernel's count of messages dropped on a full receive queue, with every message: a
    // flood must not make lost commands silent (GatewayDrops.CanRxDroppedKernel).
    if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0) {
      throw sys_error(errno, "J1939 socket: SO_RXQ_OVFL");
    }
    std::vector<j1939_filter> filters;
    for (std::uint32_t pgn : config_.pgns) {
      j1939_filter f{};
      f.pgn = pgn;
      f.pgn_mask = is_pdu1(pgn) ? J1939_PGN_PDU1_MAX : J1939_PGN_MAX;
      filters.push_back(f);
    }
    if (!filters.empty() &&
        ::setsockopt(fd, SOL_CAN_J1939, SO_J1939_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(j1939_filter))) < 0) {
      throw sys_error(errno, "J1939 socket: SO_J1939_FILTER");
    }
    if (const int err = bind_to(J1939_IDLE_ADDR); err != 0) {
      throw sys_error(err, "J1939 socket: bind to '" + config_.interface + "'");
    }
    running_ = true;
    wait_read();
  }

  void stop() noexcept {
    running_ = false;
    boost::system::error_code ignored;
    retry_.cancel();
    drain_timer_.cancel();
    sd_.close(ignored);
    queue_.clear();
  }

  void claim(std::uint8_t address) noexcept {
    if (!running_) return;
    if (const int err = bind_to(address); err != 0) {
      ++counters_.dropped;
      return;
    }
    J1939Message m;
    m.pgn = J1939_PGN_ADDRESS_CLAIMED;
    m.destination = kGlobalAddress;
    m.priority = 6;
    m.size = 8;
    for (int i = 0; i < 8; ++i)
      m.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(config_.name >> (8 * i));
    // Claims go first: nothing else may leave from a new address before its claim.
    queue_.push_front(m);
    flush();
  }

  void send(const J1939Message& m) noexcept {
    if (!running_) return;
    if (queue_.size() >= config_.tx_capacity) {
      ++counters_.dropped;
      return;
    }
    queue_.push_back(m);
    flush();
  }

  void drain(std::chrono::milliseconds limit, std::function<void(std::size_t)> done) {
    drain_done_ = std::move(done);
    drain_timer_.expires_after(limit);
    auto self = shared_from_this();
    drain_timer_.async_wait([self](boost::system::error_code ec) {
      if (ec) return;
      self->finish_drain();
    });
    if (queue_.empty()) finish_drain();
  }

  J1939Counters counters() const noexcept { return counters_; }
  std::size_t queued() const noexcept { return queue_.size(); }

 private:
  int bind_to(std::uint8_t address) noexcept {
    sockaddr_can a{};
    a.can_family = AF_CAN;
    a.can_ifindex = static_cast<int>(ifindex_);
    a.can_addr.j1939.name = config_.name;
    a.can_addr.j1939.addr = address;
    a.can_addr.j1939.pgn = J1939_NO_PGN;
    if (::bind(sd_.native_handle(), reinterpret_cast<const sockaddr*>(&a), sizeof a) < 0) {
      return errno;
    }
    return 0;
  }

  void finish_drain() {
    if (!drain_done_) return;
    auto done = std::move(drain_done_);
    drain_done_ = nullptr;
    drain_timer_.cancel();
    done(queue_.size());
  }

  // Sends from the front of the queue until it is empty or the socket pushes back.
  void flush() noexcept {
    while (running_ && !queue_.empty() && !retry_pending_) {
      const J1939Message& m = queue_.front();
      const int prio = m.priority;
      ::setsockopt(sd_.native_handle(), SOL_CAN_J1939, SO_J1939_SEND_PRIO, &prio, sizeof prio);
      sockaddr_can to{};
      to.can_family = AF_CAN;
      to.can_ifindex = static_cast<int>(ifindex_);
      to.can_addr.j1939.name = J1939_NO_NAME;
      to.can_addr.j1939.addr = m.destination;
      to.can_addr.j1939.pgn = m.pgn;
      const ssize_t n = ::sendto(sd_.native_handle(), m.data.data(), m.size, MSG_DONTWAIT,
                                 reinterpret_cast<const sockaddr*>(&to), sizeof to);
      if (n >= 0) {
        ++counters_.sent;
        queue_.pop_front();
        continue;
      }
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS || err == ENETDOWN ||
          err == EBUSY) {
        // EBUSY: a transport session to the same destination is still running.
        ++counters_.retried;
        if (err == ENETDOWN) ++counters_.link_down_events;
        schedule_retry();
        return;
      }
      if (err == EADDRNOTAVAIL || err == EHOSTUNREACH || err == EPROTO) {
        ++counters_.not_claimed;
      } else {
        ++counters_.dropped;
      }
      queue_.pop_front();
    }
    if (queue_.empty() && drain_done_) finish_drain();
  }

  void schedule_retry() noexcept {
    retry_pending_ = true;
    retry_.expires_after(kRetryDelay);
    auto self = shared_from_this();
    retry_.async_wait([self](boost::system::error_code ec) {
      self->retry_pending_ = false;
      if (ec || !self->running_) return;
      self->flush();
    });
  }

  void wait_read() {
    auto self = shared_from_this();
    sd_.async_wait(boost::asio::posix::stream_descriptor::wait_read,
                   [self](boost::system::error_code ec) {
                     if (ec || !self->running_) return;
                     self->read_all();
                     self->wait_read();
                   });
  }

  void read_all() {
    for (int i = 0; i < 64; ++i) {  // bounded, so a flood cannot starve the timers
      J1939Message m;
      sockaddr_can from{};
      iovec iov{m.data.data(), m.data.size()};
      alignas(cmsghdr) char control[256];
      msghdr msg{};
      msg.msg_name = &from;
      msg.msg_namelen = sizeof from;
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      const ssize_t n = ::recvmsg(sd_.native_handle(), &msg, MSG_DONTWAIT);
      if (n < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK && errno != ENETDOWN) {
          ++counters_.receive_errors;
        }
        return;
      }
      m.size = static_cast<std::size_t>(n);
      m.pgn = from.can_addr.j1939.pgn;
      m.source = from.can_addr.j1939.addr;
      m.source_name = from.can_addr.j1939.name;
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_CAN_J1939 && c->cmsg_type == SCM_J1939_DEST_ADDR) {
          std::memcpy(&m.destination, CMSG_DATA(c), 1);
        } else if (c->cmsg_level == SOL_CAN_J1939 && c->cmsg_type == SCM_J1939_PRIO) {
          std::memcpy(&m.priority, CMSG_DATA(c), 1);
        } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t dropped = 0;  // cumulative since the socket was opened
          std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
          counters_.rx_queue_overflow_drops = dropped;
        } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
          timeval tv{};
          std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
          m.kernel_time = std::chrono::system_clock::time_point(
              std::chrono::seconds(tv.tv_sec) + std::chrono::microseconds(tv.tv_usec));
        }
      }
      ++counters_.received;
      if (on_message_) on_message_(m);
      if (!running_) return;
    }
  }

  J1939TransportConfig config_;
  MessageHandler on_message_;
  boost::asio::posix::stream_descriptor sd_;
  boost::asio::steady_timer retry_;
  boost::asio::steady_timer drain_timer_;
  std::function<void(std::size_t)> drain_done_;
  unsigned ifindex_ = 0;
  std::deque<J1939Message> queue_;
  bool retry_pending_ = false;
  bool running_ = false;
  J1939Counters counters_;
};

J1939Transport::J1939Transport(boost::asio::any_io_executor ex, J1939TransportConfig config,
                               MessageHandler on_message)
    : impl_(std::make_shared<Impl>(std::move(ex), std::move(config), std::move(on_message))) {}

J1939Transport::~J1939Transport() {
  impl_->stop();
}

void J1939Transport::start() {
  impl_->start();
}
void J1939Transport::stop() noexcept {
  impl_->stop();
}
void J1939Transport::claim(std::uint8_t address) noexcept {
  impl_->claim(address);
}
void J1939Transport::send(const J1939Message& m) noexcept {
  impl_->send(m);
}
void J1939Transport::drain(std::chrono::milliseconds limit, std::function<void(std::size_t)> done) {
  impl_->drain(limit, std::move(done));
}
J1939Counters J1939Transport::counters() const noexcept {
  return impl_->counters();
}
std::size_t J1939Transport::queued() const noexcept {
  return impl_->queued();
}

}  // namespace cgw::can::j1939
