// The serial link's life cycle as a pure state machine: open, report `connected`, watch for
// `no_data`, and after a read error, EOF or removal close, report `disconnected` and reopen with
// exponential backoff (100 ms doubling to 2 s by default) until the device returns. A hint that
// the device path (re)appeared (inotify, gateway/serial/device_path_watch.hpp) makes the next
// attempt immediate, so a returning device is reopened within milliseconds whatever the backoff
// has grown to. The Asio reader turns its I/O and timer into events and performs the actions.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>

#include "gateway/serial/compass_sample.hpp"

namespace cgw::serial {

enum class LinkState : std::uint8_t {
  disconnected,  // port closed: never opened, open failed, or lost
  connected,     // port open, valid samples arriving (or not yet overdue)
  no_data,       // port open but no valid sample for the no_data timeout
};

std::string_view to_string(LinkState s) noexcept;

struct BackoffPolicy {
  std::chrono::milliseconds initial{100};
  std::chrono::milliseconds max{2000};
};

struct LinkTiming {
  BackoffPolicy backoff;
  std::chrono::milliseconds no_data_timeout{2000};
  // Hints closer together than this do not cause more open attempts (a burst of inotify events).
  std::chrono::milliseconds min_hint_spacing{20};
};

enum class LinkEvent : std::uint8_t {
  start,
  open_succeeded,
  open_failed,
  io_failed,        // read or write error, EOF
  valid_sample,     // a sample with at least one measurement
  device_appeared,  // the device path was created, moved into place or changed permissions
  timer,            // the time returned by next_wake() has come (early or late is harmless)
  stop,
};

struct LinkActions {
  bool open_port = false;           // try to open now, then report open_succeeded or open_failed
  bool close_port = false;          // close the port (before any open_port in the same actions)
  bool send_init = false;           // send the init sequence on the freshly opened port
  std::optional<LinkState> notify;  // a state change for the consumer
};

class LinkMachine {
 public:
  explicit LinkMachine(LinkTiming timing = {}) noexcept;

  LinkActions handle(LinkEvent event, Clock::time_point now) noexcept;

  // When the machine next needs a `timer` event: a retry, or the no_data deadline.
  std::optional<Clock::time_point> next_wake() const noexcept;

  LinkState state() const noexcept { return reported_.value_or(LinkState::disconnected); }
  bool port_open() const noexcept { return phase_ == Phase::open; }
  // The delay the next failed open will add before retrying.
  std::chrono::milliseconds next_backoff() const noexcept { return backoff_; }

 private:
  enum class Phase : std::uint8_t { idle, opening, waiting, open, stopped };

  void notify(LinkActions& a, LinkState s) noexcept;
  void schedule_retry(Clock::time_point now) noexcept;
  void begin_open(LinkActions& a, Clock::time_point now) noexcept;

  LinkTiming timing_;
  Phase phase_ = Phase::idle;
  std::optional<LinkState> reported_;
  std::chrono::milliseconds backoff_;
  Clock::time_point retry_at_{};
  Clock::time_point last_attempt_{};
  Clock::time_point last_valid_{};
};

}  // namespace cgw::serial
