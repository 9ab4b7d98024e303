// CAN_RAW and socket-level options as Boost.Asio settable socket options, for
// RawProtocol::socket::set_option (can/raw_protocol.hpp). Kernel semantics (can.rst): a frame is
// received when (id & mask) == (filter.can_id & mask) for any filter; error frames only for the
// classes in the error mask; loopback (on by default) lets other local sockets such as candump see
// our frames; receive-own (off by default) echoes them to this socket too.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <sys/socket.h>

namespace cgw::can {

// Error classes the transport asks for by default: everything that changes the bus state, not
// the per-bit bus errors (CAN_ERR_BUSERROR, CAN_ERR_PROT, CAN_ERR_ACK) that can flood.
inline constexpr can_err_mask_t kDefaultErrorMask =
    CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED | CAN_ERR_TRX;

namespace option_detail {
template <int Level, int Name, class T>
class ValueOption {
 public:
  explicit ValueOption(T v) noexcept : value_(v) {}
  template <class Protocol>
  int level(const Protocol&) const noexcept {
    return Level;
  }
  template <class Protocol>
  int name(const Protocol&) const noexcept {
    return Name;
  }
  template <class Protocol>
  const T* data(const Protocol&) const noexcept {
    return &value_;
  }
  template <class Protocol>
  std::size_t size(const Protocol&) const noexcept {
    return sizeof(T);
  }

 private:
  T value_;
};
}  // namespace option_detail

// CAN_RAW_FILTER. An empty list receives no data frames at all (error frames still arrive per
// the error mask).
class ReceiveFilters {
 public:
  explicit ReceiveFilters(std::vector<can_filter> filters) : filters_(std::move(filters)) {}
  template <class Protocol>
  int level(const Protocol&) const noexcept {
    return SOL_CAN_RAW;
  }
  template <class Protocol>
  int name(const Protocol&) const noexcept {
    return CAN_RAW_FILTER;
  }
  template <class Protocol>
  const void* data(const Protocol&) const noexcept {
    return filters_.empty() ? nullptr : filters_.data();
  }
  template <class Protocol>
  std::size_t size(const Protocol&) const noexcept {
    return filters_.size() * sizeof(can_filter);
  }

 private:
  std::vector<can_filter> filters_;
};

using ErrorFilter = option_detail::ValueOption<SOL_CAN_RAW, CAN_RAW_ERR_FILTER, can_err_mask_t>;

class Loopback : public option_detail::ValueOption<SOL_CAN_RAW, CAN_RAW_LOOPBACK, int> {
 public:
  explicit Loopback(bool on) noexcept : ValueOption(on ? 1 : 0) {}
};

class ReceiveOwnMessages
    : public option_detail::ValueOption<SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, int> {
 public:
  explicit ReceiveOwnMessages(bool on) noexcept : ValueOption(on ? 1 : 0) {}
};

// SO_TIMESTAMPNS: the kernel attaches its receive time (CLOCK_REALTIME, ns) to every frame.
class KernelTimestamps : public option_detail::ValueOption<SOL_SOCKET, SO_TIMESTAMPNS, int> {
 public:
  explicit KernelTimestamps(bool on) noexcept : ValueOption(on ? 1 : 0) {}
};

// SO_RXQ_OVFL: the kernel reports how many frames it dropped because our receive queue was full.
class ReceiveQueueOverflowCount : public option_detail::ValueOption<SOL_SOCKET, SO_RXQ_OVFL, int> {
 public:
  explicit ReceiveQueueOverflowCount(bool on) noexcept : ValueOption(on ? 1 : 0) {}
};

}  // namespace cgw::can
