// The decision logic of the SocketCAN transport, free of Asio and of real sockets so it can be
// tested with a fake port and a fake clock: the bounded send queue (can/tx_queue.hpp), what each
// send error means, when to retry, when the link is down or gone, when to reopen. The Asio layer
// (can/socket_can_transport.hpp) only performs the I/O it is told to and calls service() again
// at the Wakeup the core returns.
//
//   ENOBUFS      driver queue full: keep the frame, retry after a short delay that doubles up to
//                enobufs_retry_max while the condition persists (counted)
//   EAGAIN       socket send buffer full: wait until writable (counted)
//   ENETDOWN     interface down: BusState::down, keep the socket and the queue, probe the link
//                every link_probe_interval, resume when it is up
//   ENODEV/ENXIO interface gone: BusState::down, reopen with exponential backoff
//   other        the frame cannot be sent: drop it, count it (must-deliver frames separately)
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <system_error>

#include <linux/can.h>

#include "can/bus_state_tracker.hpp"
#include "can/tx_queue.hpp"

namespace cgw::can {

using TransportClock = std::chrono::steady_clock;

// The I/O the core asks for.
class CanPort {
 public:
  virtual ~CanPort() = default;
  // One non-blocking send of one frame: {} or the errno as a std::error_code.
  virtual std::error_code write(const can_frame& f) noexcept = 0;
  // Is the interface up, down, or gone (deleted, or recreated under a new index)?
  virtual LinkState probe_link() noexcept = 0;
  // Close the socket, open a new one, set its options, bind it to the interface again.
  virtual std::error_code reopen() noexcept = 0;
};

struct TransportTimings {
  std::chrono::milliseconds enobufs_retry_initial{2};
  std::chrono::milliseconds enobufs_retry_max{50};
  std::chrono::milliseconds link_probe_interval{200};
  std::chrono::milliseconds reopen_initial{50};
  std::chrono::milliseconds reopen_max{2000};
};

struct TransportCounters {
  std::uint64_t sent = 0;
  std::uint64_t enobufs = 0;      // ENOBUFS results (each followed by a timed retry)
  std::uint64_t would_block = 0;  // EAGAIN results (each followed by a wait for writability)
  std::uint64_t send_errors = 0;  // frames dropped on other send errors
  std::uint64_t must_deliver_failed = 0;  // ... of which must-deliver frames
  std::uint64_t link_down_events = 0;
  std::uint64_t device_gone_events = 0;
  std::uint64_t reopen_attempts = 0;
  std::uint64_t reopens = 0;  // successful reopens
  std::uint64_t frames_received = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t receive_errors = 0;           // unexpected receive errors (not down/gone)
  std::uint64_t rx_queue_overflow_drops = 0;  // SO_RXQ_OVFL: the kernel dropped our frames
  TxQueueCounters queue;

  // Frames we were asked to send and never sent (GatewayHealth.CanFramesDropped).
  std::uint64_t frames_not_sent() const noexcept {
    return queue.replaced + queue.evicted + queue.refused_periodic + queue.refused_must_deliver +
           send_errors;
  }
};

// What the I/O layer must arrange before calling service() again.
struct Wakeup {
  enum class Kind : std::uint8_t {
    idle,           // nothing to do until the next push (or receive event)
    at_time,        // call service() at `at`
    when_writable,  // call on_writable() then service() once the socket is writable
  };
  Kind kind = Kind::idle;
  TransportClock::time_point at{};

  friend bool operator==(const Wakeup&, const Wakeup&) = default;
};

enum class SendErrorClass : std::uint8_t {
  retry_later,
  wait_writable,
  link_down,
  device_gone,
  fatal
};
SendErrorClass classify_send_error(std::error_code ec) noexcept;

class TransportCore {
 public:
  TransportCore(std::size_t tx_capacity, TransportTimings timings);

  // Queue a frame (the caller then calls service()).
  PushResult push(const can_frame& f, TxClass cls) noexcept;

  // Do whatever can be done now: reopen, probe the link, send queued frames.
  Wakeup service(CanPort& port, TransportClock::time_point now) noexcept;

  void on_writable() noexcept { waiting_writable_ = false; }
  void on_frame_received() noexcept;
  void on_error_frame(const can_frame& f) noexcept;
  void on_receive_error(std::error_code ec, TransportClock::time_point now) noexcept;
  void on_rx_queue_overflow(std::uint32_t dropped_total) noexcept;

  BusState bus_state() const noexcept { return tracker_.state(); }
  LinkState link() const noexcept { return tracker_.link(); }
  std::size_t queued() const noexcept { return queue_.size(); }
  TransportCounters counters() const noexcept;

 private:
  void enter_down(TransportClock::time_point now) noexcept;
  void enter_gone(TransportClock::time_point now) noexcept;
  std::chrono::milliseconds reopen_delay() const noexcept;
  Wakeup pump(CanPort& port, TransportClock::time_point now, bool link_just_came_up) noexcept;

  TransportTimings timings_;
  TxQueue queue_;
  BusStateTracker tracker_;
  TransportCounters counters_;
  bool waiting_writable_ = false;
  std::optional<TransportClock::time_point> retry_at_;
  std::chrono::milliseconds enobufs_delay_;
  TransportClock::time_point next_probe_{};
  TransportClock::time_point next_reopen_{};
  unsigned reopen_failures_ = 0;
  std::uint32_t rx_overflow_total_ = 0;
};

}  // namespace cgw::can
