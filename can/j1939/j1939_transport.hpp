// The J1939 transport: the kernel's J1939 stack (a CAN_J1939 datagram socket, module can-j1939)
// on a Boost.Asio executor. The kernel does the transport protocol (BAM/RTS-CTS) both ways and
// tracks which NAME holds which address from the claims it sees; address claiming itself is the
// gateway's (can/netmgmt/address_claimer.hpp), done through this socket: claim() binds the socket
// to our NAME and the address and sends PGN 60928 with the NAME, as can-utils' j1939acd does. From
// then on every send leaves from that address, and the kernel refuses sends while the claim is
// younger than 250 ms or lost (EADDRNOTAVAIL/EHOSTUNREACH: counted, not thrown).
//
// Receiving: every PGN passing the socket filters (`TransportConfig::pgns`; addressed PGNs are
// delivered when addressed to us or to global), with source, destination, the sender's NAME
// when known, and the kernel timestamp. Sending: non-blocking; EAGAIN/ENOBUFS keep the message
// in a bounded queue retried on a short timer, ENETDOWN keeps it until the link is up again.
//
// Threading: as can/socket_can_transport.hpp — everything on the executor's thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/any_io_executor.hpp>

#include "can/j1939/j1939_message.hpp"

namespace cgw::can::j1939 {

struct J1939TransportConfig {
  std::string interface;
  std::uint64_t name = 0;           // our NAME (the socket is bound to it)
  std::vector<std::uint32_t> pgns;  // PGNs to receive (PDU1: the PF with PS 0)
  std::size_t tx_capacity = 64;
};

struct J1939Counters {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t retried = 0;                  // EAGAIN / ENOBUFS, kept and retried
  std::uint64_t dropped = 0;                  // queue full, or an error that no retry can mend
  std::uint64_t not_claimed = 0;              // refused by the stack: our address not (yet) valid
  std::uint64_t receive_errors = 0;           // unexpected receive errors
  std::uint64_t link_down_events = 0;         // ENETDOWN
  std::uint64_t rx_queue_overflow_drops = 0;  // SO_RXQ_OVFL: the kernel dropped messages for us
};

class J1939Transport {
 public:
  using MessageHandler = std::function<void(const J1939Message&)>;

  J1939Transport(boost::asio::any_io_executor ex, J1939TransportConfig config,
                 MessageHandler on_message);
  ~J1939Transport();
  J1939Transport(const J1939Transport&) = delete;
  J1939Transport& operator=(const J1939Transport&) = delete;

  // Opens the socket (bound to our NAME, no address yet) and starts receiving. Throws
  // std::system_error with the errno text when the kernel has no J1939 (EPROTONOSUPPORT: load
  // can-j1939), the interface does not exist, or an option is refused: start-up
  // misconfiguration. Later failures are counters.
  void start();
  void stop() noexcept;

  // Claim `address` (or, with 254, send "cannot claim"): rebind to it and send 60928.
  void claim(std::uint8_t address) noexcept;

  // Queue a message from our current address and send what can be sent now. `m.source` is
  // ignored (the stack sends from the address our NAME holds).
  void send(const J1939Message& m) noexcept;

  // done(left) once the queue is empty or `limit` passed.
  void drain(std::chrono::milliseconds limit, std::function<void(std::size_t left)> done);

  J1939Counters counters() const noexcept;
  std::size_t queued() const noexcept;

 private:
  class Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace cgw::can::j1939
