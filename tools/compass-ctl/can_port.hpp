// The one piece of compass-ctl that touches a file descriptor: a blocking CAN_RAW socket bound
// to one interface, with a receive that waits at most a given time. A signal that arrives while
// waiting (SIGINT) ends the wait early; the caller checks its flag. Opening throws
// std::system_error with the errno text (start-up misconfiguration: no such interface).
#pragma once

#include <optional>
#include <string>

#include <linux/can.h>

namespace cgw::ctl {

class CanPort {
 public:
  explicit CanPort(const std::string& iface);
  ~CanPort();
  CanPort(const CanPort&) = delete;
  CanPort& operator=(const CanPort&) = delete;

  // false when the kernel refused the frame (e.g. ENOBUFS, interface down); errno is kept.
  bool send(const can_frame& f);
  // A frame, or nullopt after `timeout_s` or on a signal.
  std::optional<can_frame> receive(double timeout_s);

 private:
  int fd_ = -1;
};

// Seconds on the steady clock (the `now` of every pure part).
double monotonic_now_s();

}  // namespace cgw::ctl
