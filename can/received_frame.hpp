// One frame as the transport delivers it: the kernel's frame plus the kernel's receive timestamp
// (SO_TIMESTAMPNS, CLOCK_REALTIME, taken when the frame entered the CAN stack, so queueing in our
// process does not distort it).
#pragma once

#include <chrono>
#include <optional>

#include <linux/can.h>

namespace cgw::can {

struct ReceivedFrame {
  can_frame frame{};
  std::optional<std::chrono::system_clock::time_point> kernel_time;
  bool own_echo = false;         // MSG_CONFIRM: this socket's own frame (receive-own enabled)
  bool from_local_host = false;  // MSG_DONTROUTE: sent by a socket on this host
};

}  // namespace cgw::can
