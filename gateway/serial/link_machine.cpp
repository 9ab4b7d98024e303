#include "gateway/serial/link_machine.hpp"

#include <algorithm>

namespace cgw::serial {

std::string_view to_string(LinkState s) noexcept {
  switch (s) {
    case LinkState::disconnected:
      return "disconnected";
    case LinkState::connected:
      return "connected";
    case LinkState::no_data:
      return "no_data";
  }
  return "?";
}

LinkMachine::LinkMachine(LinkTiming timing) noexcept
    : timing_(timing), backoff_(timing.backoff.initial) {}

void LinkMachine::notify(LinkActions& a, LinkState s) noexcept {
  if (reported_ == s) return;
  reported_ = s;
  a.notify = s;
}

void LinkMachine::schedule_retry(Clock::time_point now) noexcept {
  phase_ = Phase::waiting;
  retry_at_ = now + backoff_;
  backoff_ = std::min(backoff_ * 2, timing_.backoff.max);
}

void LinkMachine::begin_open(LinkActions& a, Clock::time_point now) noexcept {
  phase_ = Phase::opening;
  last_attempt_ = now;
  a.open_port = true;
}

LinkActions LinkMachine::handle(LinkEvent event, Clock::time_point now) noexcept {
  LinkActions a;
  if (phase_ == Phase::stopped) return a;
  switch (event) {
    case LinkEvent::start:
      if (phase_ == Phase::idle) begin_open(a, now);
      break;
    case LinkEvent::open_succeeded:
      if (phase_ != Phase::opening) break;
      phase_ = Phase::open;
      backoff_ = timing_.backoff.initial;
      last_valid_ = now;  // the no_data clock starts at the connection
      a.send_init = true;
      notify(a, LinkState::connected);
      break;
    case LinkEvent::open_failed:
      if (phase_ != Phase::opening) break;
      schedule_retry(now);
      notify(a, LinkState::disconnected);
      break;
    case LinkEvent::io_failed:
      if (phase_ != Phase::open) break;
      a.close_port = true;
      schedule_retry(now);
      notify(a, LinkState::disconnected);
      break;
    case LinkEvent::valid_sample:
      if (phase_ != Phase::open) break;
      last_valid_ = now;
      notify(a, LinkState::connected);
      break;
    case LinkEvent::device_appeared:
      if (phase_ != Phase::waiting) break;
      if (now - last_attempt_ >= timing_.min_hint_spacing) {
        begin_open(a, now);
      } else {
        retry_at_ = std::min(retry_at_, last_attempt_ + timing_.min_hint_spacing);
      }
      break;
    case LinkEvent::timer:
      if (phase_ == Phase::waiting && now >= retry_at_) {
        begin_open(a, now);
      } else if (phase_ == Phase::open && now >= last_valid_ + timing_.no_data_timeout) {
        notify(a, LinkState::no_data);
      }
      break;
    case LinkEvent::stop:
      a.close_port = phase_ == Phase::open;
      phase_ = Phase::stopped;
      notify(a, LinkState::disconnected);
      break;
  }
  return a;
}

std::optional<Clock::time_point> LinkMachine::next_wake() const noexcept {
  if (phase_ == Phase::waiting) return retry_at_;
  if (phase_ == Phase::open && reported_ != LinkState::no_data) {
    return last_valid_ + timing_.no_data_timeout;
  }
  return std::nullopt;
}

}  // namespace cgw::serial
