#include "can/transport_core.hpp"

#include <algorithm>
#include <cerrno>

#include "can/error_frame.hpp"

namespace cgw::can {

SendErrorClass classify_send_error(std::error_code ec) noexcept {
  if (ec == std::errc::no_buffer_space) return SendErrorClass::retry_later;
  if (ec == std::errc::resource_unavailable_try_again || ec == std::errc::operation_would_block) {
    return SendErrorClass::wait_writable;
  }
  if (ec == std::errc::network_down) return SendErrorClass::link_down;
  // ENODEV: the interface was unregistered; ENXIO: our socket lost its binding (same cause).
  if (ec == std::errc::no_such_device || ec == std::errc::no_such_device_or_address) {
    return SendErrorClass::device_gone;
  }
  return SendErrorClass::fatal;
}

TransportCore::TransportCore(std::size_t tx_capacity, TransportTimings timings)
    : timings_(timings), queue_(tx_capacity), enobufs_delay_(timings.enobufs_retry_initial) {}

PushResult TransportCore::push(const can_frame& f, TxClass cls) noexcept {
  return queue_.push(f, cls);
}

TransportCounters TransportCore::counters() const noexcept {
  TransportCounters c = counters_;
  c.queue = queue_.counters();
  return c;
}

std::chrono::milliseconds TransportCore::reopen_delay() const noexcept {
  std::chrono::milliseconds d = timings_.reopen_initial;
  for (unsigned i = 0; i < reopen_failures_ && d < timings_.reopen_max; ++i)
    d *= 2;
  return std::min(d, timings_.reopen_max);
}

void TransportCore::enter_down(TransportClock::time_point now) noexcept {
  if (tracker_.link() == LinkState::up) ++counters_.link_down_events;
  if (tracker_.link() != LinkState::gone) tracker_.on_link(LinkState::down);
  next_probe_ = now + timings_.link_probe_interval;
  retry_at_.reset();
  waiting_writable_ = false;
}

void TransportCore::enter_gone(TransportClock::time_point now) noexcept {
  if (tracker_.link() != LinkState::gone) {
    ++counters_.device_gone_events;
    reopen_failures_ = 0;
    next_reopen_ = now + reopen_delay();
  }
  tracker_.on_link(LinkState::gone);
  retry_at_.reset();
  waiting_writable_ = false;
}

Wakeup TransportCore::service(CanPort& port, TransportClock::time_point now) noexcept {
  const Wakeup w = service_link_and_queue(port, now);
  service_interface_query(port, now);
  return w;
}

Wakeup TransportCore::service_link_and_queue(CanPort& port,
                                             TransportClock::time_point now) noexcept {
  bool came_up = false;
  if (tracker_.link() == LinkState::gone) {
    if (now < next_reopen_) return {Wakeup::Kind::at_time, next_reopen_};
    ++counters_.reopen_attempts;
    if (port.reopen()) {
      ++reopen_failures_;
      next_reopen_ = now + reopen_delay();
      return {Wakeup::Kind::at_time, next_reopen_};
    }
    ++counters_.reopens;
    reopen_failures_ = 0;
    rx_overflow_total_ = 0;  // a new socket counts its drops from zero
    // A fresh socket on an interface that exists: its link decides what comes next.
    tracker_.on_link(LinkState::down);
    next_probe_ = now;
  }
  if (tracker_.link() == LinkState::down) {
    if (now < next_probe_) return {Wakeup::Kind::at_time, next_probe_};
    const LinkState l = port.probe_link();
    if (l == LinkState::gone) {
      enter_gone(now);
      return {Wakeup::Kind::at_time, next_reopen_};
    }
    if (l == LinkState::down) {
      next_probe_ = now + timings_.link_probe_interval;
      return {Wakeup::Kind::at_time, next_probe_};
    }
    tracker_.on_link(LinkState::up);
    came_up = true;
    // A controller that is up again (or another interface under the same name) may be in any
    // state: ask now rather than at the next poll.
    schedule_query(now);
  }
  if (waiting_writable_) return {Wakeup::Kind::when_writable, {}};
  if (retry_at_ && now < *retry_at_) return {Wakeup::Kind::at_time, *retry_at_};
  retry_at_.reset();
  return pump(port, now, came_up);
}

Wakeup TransportCore::pump(CanPort& port, TransportClock::time_point now,
                           bool link_just_came_up) noexcept {
  bool stale_error_consumed = false;
  while (!queue_.empty()) {
    const BatchWriteResult r = port.write_batch(queue_.front_run(kMaxBatch));
    if (r.sent > 0) {
      counters_.sent += r.sent;
      enobufs_delay_ = timings_.enobufs_retry_initial;
      queue_.pop_front(r.sent);
    }
    if (!r.error) continue;
    const TxQueue::Entry& e = queue_.front();  // the frame that failed
    switch (classify_send_error(r.error)) {
      case SendErrorClass::retry_later:
        ++counters_.enobufs;
        retry_at_ = now + enobufs_delay_;
        enobufs_delay_ = std::min(enobufs_delay_ * 2, timings_.enobufs_retry_max);
        return {Wakeup::Kind::at_time, *retry_at_};
      case SendErrorClass::wait_writable:
        ++counters_.would_block;
        waiting_writable_ = true;
        return {Wakeup::Kind::when_writable, {}};
      case SendErrorClass::link_down:
        // The socket reports a link-down once (its pending error) even when the link is already
        // back; right after a probe saw it up, that report is stale: try again at once.
        if (link_just_came_up && !stale_error_consumed) {
          stale_error_consumed = true;
          continue;
        }
        enter_down(now);
        return {Wakeup::Kind::at_time, next_probe_};
      case SendErrorClass::device_gone:
        enter_gone(now);
        return {Wakeup::Kind::at_time, next_reopen_};
      case SendErrorClass::fatal:
        ++counters_.send_errors;
        if (e.cls == TxClass::must_deliver) ++counters_.must_deliver_failed;
        queue_.pop_front();
        continue;
    }
  }
  return {};
}

void TransportCore::on_frame_received() noexcept {
  ++counters_.frames_received;
}

void TransportCore::on_error_frame(const can_frame& f, TransportClock::time_point now) noexcept {
  const auto info = classify_error_frame(f);
  if (!info) return;
  ++counters_.error_frames;
  if (info->state == ControllerState::unchanged) return;
  ++counters_.error_frames_with_state;
  // Only an interface that reports a state can tell whether the frame was true; for one that
  // does not (vcan), asking again would only let any sender of error frames drive our queries.
  if (tracker_.source() != BusStateSource::interface) return;
  const TransportClock::time_point at =
      last_query_sent_ ? std::max(now, *last_query_sent_ + timings_.state_requery_min_gap) : now;
  if (!query_due_ || at < *query_due_) {
    query_due_ = at;
    ++counters_.interface_requeries_on_hint;
  }
}

void TransportCore::schedule_query(TransportClock::time_point at) noexcept {
  if (!query_due_ || at < *query_due_) query_due_ = at;
}

void TransportCore::query_interface_soon(TransportClock::time_point now) noexcept {
  schedule_query(now);
}

void TransportCore::service_interface_query(CanPort& port,
                                            TransportClock::time_point now) noexcept {
  if (query_deadline_ && now >= *query_deadline_) {
    on_interface_query_failed(std::make_error_code(std::errc::timed_out), now);
  }
  // Down or gone, the link decides the state; coming up schedules a query.
  if (tracker_.link() != LinkState::up || query_deadline_) return;
  if (!query_due_ || now < *query_due_) return;
  query_due_.reset();
  last_query_sent_ = now;
  ++counters_.interface_queries;
  if (const std::error_code ec = port.request_interface_report()) {
    on_interface_query_failed(ec, now);
    return;
  }
  query_deadline_ = now + timings_.state_query_timeout;
}

void TransportCore::on_interface_report(const InterfaceReport& r,
                                        TransportClock::time_point now) noexcept {
  query_deadline_.reset();
  ++counters_.interface_reports;
  query_failures_in_a_row_ = 0;
  report_ = r;
  tracker_.on_interface_state(r.can_state);
  // A hint that came while this query was in flight keeps its earlier time.
  schedule_query(now + timings_.state_poll_interval);
}

void TransportCore::on_interface_query_failed(std::error_code,
                                              TransportClock::time_point now) noexcept {
  query_deadline_.reset();
  ++counters_.interface_query_failures;
  // One lost answer is no news: the last state stands. Several in a row and it is no longer
  // known.
  if (++query_failures_in_a_row_ >= kQueryFailuresBeforeLinkOnly) {
    tracker_.on_interface_state(std::nullopt);
    report_.reset();
  }
  schedule_query(now + timings_.state_poll_interval);
}

std::optional<TransportClock::time_point> TransportCore::next_interface_query_at() const noexcept {
  if (query_deadline_) return query_deadline_;
  if (tracker_.link() != LinkState::up) return std::nullopt;
  return query_due_;
}

void TransportCore::on_receive_error(std::error_code ec, TransportClock::time_point now) noexcept {
  switch (classify_send_error(ec)) {
    case SendErrorClass::link_down:
      if (tracker_.link() == LinkState::up) enter_down(now);
      return;
    case SendErrorClass::device_gone:
      enter_gone(now);
      return;
    case SendErrorClass::retry_later:
    case SendErrorClass::wait_writable:
    case SendErrorClass::fatal:
      ++counters_.receive_errors;
      return;
  }
}

void TransportCore::on_rx_queue_overflow(std::uint32_t dropped_total) noexcept {
  // The kernel reports a running total (it wraps at 2^32); count what is new.
  counters_.rx_queue_overflow_drops +=
      static_cast<std::uint32_t>(dropped_total - rx_overflow_total_);
  rx_overflow_total_ = dropped_total;
}

}  // namespace cgw::can
