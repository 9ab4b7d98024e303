// The gateway's CAN transport: one CAN_RAW socket (classic CAN; CAN FD is out of scope, see
// docs/can-protocol.md) on a Boost.Asio executor. Receives the frames passing the kernel filters
// with their kernel timestamps (in recvmmsg batches), counts error frames, watches the link, asks
// the interface for its controller state over rtnetlink (can/link_query.hpp), and sends through
// the bounded queue with the retry/down/reopen policy of can/transport_core.hpp; the Asio
// handlers here only perform the I/O that policy asks for.
//
// Threading: every member function must be called on the executor's thread (or with the
// executor's strand held); handlers run there too. Destroying the transport cancels everything;
// handlers still queued in the io_context then find a stopped transport and do nothing.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <boost/asio/any_io_executor.hpp>

#include <linux/can.h>

#include "can/protocol_enums.hpp"
#include "can/received_frame.hpp"
#include "can/socket_options.hpp"
#include "can/transport_core.hpp"
#include "can/tx_queue.hpp"

namespace cgw::can {

struct TransportConfig {
  std::string interface {};           // e.g. "can0", "vcan0"
  std::vector<can_filter> filters{};  // data frames to receive; empty = none
  can_err_mask_t error_mask = kDefaultErrorMask;
  bool loopback = true;          // other local sockets (candump) see our frames
  bool receive_own = false;      // this socket receives its own frames
  int receive_buffer_bytes = 0;  // SO_RCVBUF; 0 = the kernel's default (rmem_default)
  std::size_t tx_capacity = 32;
  TransportTimings timings{};
};

class SocketCanTransport {
 public:
  using FrameHandler = std::function<void(const ReceivedFrame&)>;
  using BusStateHandler = std::function<void(BusState)>;

  SocketCanTransport(boost::asio::any_io_executor ex, TransportConfig config, FrameHandler on_frame,
                     BusStateHandler on_bus_state = {});
  ~SocketCanTransport();
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  // Opens and binds the socket, asks the interface for its first report (so bus_state_source()
  // is known when start() returns) and starts receiving. Throws std::system_error (with the
  // errno text) when the CAN socket cannot be set up: no CAN support in the kernel, no such
  // interface, a bad option — all start-up misconfiguration. Later failures, and a failed
  // interface query, are states and counters, never exceptions. on_bus_state is called, from
  // the executor, for every change from Active (the state before start()).
  void start();
  void stop() noexcept;

  // Calls done(left) on the executor once the send queue is empty, or when `limit` has passed
  // with `left` frames still queued (stop() then drops them). For a clean exit: the last
  // acknowledgements and CalibrationStatus should reach a congested bus before the socket
  // closes. Sending goes on as usual meanwhile (retries, waits for writability).
  void drain(std::chrono::milliseconds limit, std::function<void(std::size_t left)> done);

  // Queue a frame and send what can be sent now.
  PushResult send(const can_frame& f, TxClass cls) noexcept;
  // Queue a sample's frames and send them with one system call (sendmmsg), `now` being the
  // caller's reading of TransportClock (the sample's), so sending reads no clock of its own.
  // Returns how many were refused (the queue full of must-deliver frames).
  std::size_t send(std::span<const TxFrame> frames, TransportClock::time_point now) noexcept;

  BusState bus_state() const noexcept;
  // interface: BusState is the controller's own state (IFLA_CAN_STATE), error frames only make
  // the transport ask again; link only: the interface reports no controller state (vcan,
  // vxcan) or did not answer, BusState is Active or Down, error frames are only counted.
  BusStateSource bus_state_source() const noexcept;
  // The interface's last report (kind, up, controller state, error counters) while believed.
  std::optional<InterfaceReport> interface_report() const noexcept;
  LinkState link() const noexcept;
  TransportCounters counters() const noexcept;
  std::size_t queued() const noexcept;
  // Called from the frame handler: the steady time read once for the batch being delivered, so
  // the handler need not read the clock per frame (inside UML every clock read is a system call,
  // as costly as the receive itself). At most one receive turn (64 frames) old.
  TransportClock::time_point receive_time() const noexcept;

 private:
  class Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace cgw::can
