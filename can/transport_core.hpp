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
//
// The bus state (can/bus_state_tracker.hpp) comes from the interface, not from error frames,
// because any local process can send an error frame. While the link is up the core asks the
// interface for its report (RTM_GETLINK, CanPort::request_interface_report) every
// state_poll_interval, at once when the link comes up or the socket was reopened, and — when the
// interface does report a controller state — soon after an error frame (at most once per
// state_requery_min_gap): an error frame is a hint that the state may have changed, never the
// state. An interface without a controller state (vcan, vxcan) stays Active/Down from its link;
// its error frames are only counted. A query that fails keeps the last state;
// kQueryFailuresBeforeLinkOnly failures in a row fall back to the link only.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <system_error>

#include <linux/can.h>

#include "can/bus_state_tracker.hpp"
#include "can/netlink_link_report.hpp"
#include "can/tx_queue.hpp"

namespace cgw::can {

using TransportClock = std::chrono::steady_clock;

// What a batch send did: the first `sent` frames went out; when that is fewer than all, `error`
// is why the next one did not.
struct BatchWriteResult {
  std::size_t sent = 0;
  std::error_code error{};
};

// The I/O the core asks for.
class CanPort {
 public:
  virtual ~CanPort() = default;
  // One non-blocking send of one frame: {} or the errno as a std::error_code.
  virtual std::error_code write(const can_frame& f) noexcept = 0;
  // Non-blocking sends of the frames in order, stopping at the first that fails. The default is
  // write() per frame; a socket sends them with one sendmmsg, so a sample's frames cost one
  // system call.
  virtual BatchWriteResult write_batch(std::span<const TxFrame> frames) noexcept {
    BatchWriteResult r;
    for (const TxFrame& f : frames) {
      r.error = write(f.frame);
      if (r.error) break;
      ++r.sent;
    }
    return r;
  }
  // Is the interface up, down, or gone (deleted, or recreated under a new index)?
  virtual LinkState probe_link() noexcept = 0;
  // Close the socket, open a new one, set its options, bind it to the interface again.
  virtual std::error_code reopen() noexcept = 0;
  // Send one query for the interface's report without waiting for it ({} or the errno); the
  // answer comes back later through TransportCore::on_interface_report or
  // on_interface_query_failed.
  virtual std::error_code request_interface_report() noexcept = 0;
};

struct TransportTimings {
  std::chrono::milliseconds enobufs_retry_initial{2};
  std::chrono::milliseconds enobufs_retry_max{50};
  std::chrono::milliseconds link_probe_interval{200};
  std::chrono::milliseconds reopen_initial{50};
  std::chrono::milliseconds reopen_max{2000};
  std::chrono::milliseconds state_poll_interval{1000};   // interface report while the link is up
  std::chrono::milliseconds state_requery_min_gap{100};  // an error frame's re-query, at most
  std::chrono::milliseconds state_query_timeout{1000};   // unanswered by then: failed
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
  std::uint64_t receive_calls = 0;  // recvmmsg calls (frames_received / receive_calls: batching)
  // Error frames received, from the controller or from any local process: counted, never taken
  // as the bus state.
  std::uint64_t error_frames = 0;
  std::uint64_t error_frames_with_state = 0;      // ... of which claim a controller state
  std::uint64_t receive_errors = 0;               // unexpected receive errors (not down/gone)
  std::uint64_t rx_queue_overflow_drops = 0;      // SO_RXQ_OVFL: the kernel dropped our frames
  std::uint64_t interface_queries = 0;            // RTM_GETLINK requests sent
  std::uint64_t interface_reports = 0;            // ... answered with the interface's report
  std::uint64_t interface_query_failures = 0;     // ... refused, unanswered or unreadable
  std::uint64_t interface_requeries_on_hint = 0;  // queries brought forward by an error frame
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
  static constexpr std::size_t kMaxBatch = 16;  // frames per CanPort::write_batch (sendmmsg)

  static constexpr unsigned kQueryFailuresBeforeLinkOnly = 3;

  TransportCore(std::size_t tx_capacity, TransportTimings timings);

  // Queue a frame (the caller then calls service()).
  PushResult push(const can_frame& f, TxClass cls) noexcept;

  // Do whatever can be done now: reopen, probe the link, send queued frames, query the
  // interface. The returned Wakeup is for the link and the queue; the interface queries have
  // their own time, next_interface_query_at().
  Wakeup service(CanPort& port, TransportClock::time_point now) noexcept;

  void on_writable() noexcept { waiting_writable_ = false; }
  void on_frame_received() noexcept;
  void on_receive_call() noexcept { ++counters_.receive_calls; }
  void on_error_frame(const can_frame& f, TransportClock::time_point now) noexcept;
  void on_receive_error(std::error_code ec, TransportClock::time_point now) noexcept;
  void on_rx_queue_overflow(std::uint32_t dropped_total) noexcept;

  // Interface queries. The first one is asked for by the I/O layer at start; from then on the
  // core schedules them. ENODEV from a query is a failure here: the socket's own ENODEV is what
  // makes the link gone.
  void query_interface_soon(TransportClock::time_point now) noexcept;
  void on_interface_report(const InterfaceReport& r, TransportClock::time_point now) noexcept;
  void on_interface_query_failed(std::error_code ec, TransportClock::time_point now) noexcept;
  bool interface_query_in_flight() const noexcept { return query_deadline_.has_value(); }
  // When service() must run for the interface queries: the next poll or the in-flight query's
  // deadline; nullopt when none is due (link not up, nothing scheduled).
  std::optional<TransportClock::time_point> next_interface_query_at() const noexcept;

  BusState bus_state() const noexcept { return tracker_.state(); }
  BusStateSource bus_state_source() const noexcept { return tracker_.source(); }
  // The interface's last report while it is believed (reset after repeated failures).
  const std::optional<InterfaceReport>& interface_report() const noexcept { return report_; }
  LinkState link() const noexcept { return tracker_.link(); }
  std::size_t queued() const noexcept { return queue_.size(); }
  TransportCounters counters() const noexcept;

 private:
  void enter_down(TransportClock::time_point now) noexcept;
  void enter_gone(TransportClock::time_point now) noexcept;
  std::chrono::milliseconds reopen_delay() const noexcept;
  Wakeup pump(CanPort& port, TransportClock::time_point now, bool link_just_came_up) noexcept;
  Wakeup service_link_and_queue(CanPort& port, TransportClock::time_point now) noexcept;
  void service_interface_query(CanPort& port, TransportClock::time_point now) noexcept;
  void schedule_query(TransportClock::time_point at) noexcept;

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
  std::optional<TransportClock::time_point> query_due_;       // next query to send
  std::optional<TransportClock::time_point> query_deadline_;  // in flight until
  std::optional<TransportClock::time_point> last_query_sent_;
  unsigned query_failures_in_a_row_ = 0;
  std::optional<InterfaceReport> report_;
};

}  // namespace cgw::can
