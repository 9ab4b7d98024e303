// SocketCAN CAN_RAW as a native Boost.Asio protocol, so a CAN socket is an ordinary
// boost::asio::basic_raw_socket: async_receive/async_send, cancellation and executors all work as
// for any other Asio socket. One receive or send moves exactly one `struct can_frame` (classic
// CAN; CAN FD is out of scope, see docs/can-protocol.md).
//
// Frames, IDs and flags are the kernel's (<linux/can.h>): bit 31 of can_id marks an extended
// 29-bit ID (CAN_EFF_FLAG), bit 29 an error frame (CAN_ERR_FLAG).
#pragma once

#include <cstddef>
#include <string>
#include <system_error>

#include <boost/asio/basic_raw_socket.hpp>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/socket.h>

namespace cgw::can {

class RawEndpoint;

// The protocol tag Asio needs: family AF_CAN, type SOCK_RAW, protocol CAN_RAW.
class RawProtocol {
 public:
  using endpoint = RawEndpoint;
  using socket = boost::asio::basic_raw_socket<RawProtocol>;

  int family() const noexcept { return AF_CAN; }
  int type() const noexcept { return SOCK_RAW; }
  int protocol() const noexcept { return CAN_RAW; }

  friend bool operator==(const RawProtocol&, const RawProtocol&) noexcept { return true; }
};

// A CAN endpoint is an interface index (0 = all CAN interfaces, for receiving only).
class RawEndpoint {
 public:
  using protocol_type = RawProtocol;
  using data_type = sockaddr;

  RawEndpoint() noexcept : RawEndpoint(0) {}
  explicit RawEndpoint(int interface_index) noexcept {
    addr_.can_family = AF_CAN;
    addr_.can_ifindex = interface_index;
  }

  protocol_type protocol() const noexcept { return {}; }
  int interface_index() const noexcept { return addr_.can_ifindex; }

  // The accessors Asio's socket implementation calls.
  data_type* data() noexcept { return reinterpret_cast<data_type*>(&addr_); }
  const data_type* data() const noexcept { return reinterpret_cast<const data_type*>(&addr_); }
  std::size_t size() const noexcept { return sizeof(addr_); }
  std::size_t capacity() const noexcept { return sizeof(addr_); }
  void resize(std::size_t) noexcept {}

  friend bool operator==(const RawEndpoint& a, const RawEndpoint& b) noexcept {
    return a.addr_.can_ifindex == b.addr_.can_ifindex;
  }

 private:
  sockaddr_can addr_{};
};

// The kernel's index of interface `name` (e.g. "vcan0"), or an error carrying errno (ENODEV when
// there is no such interface). Interface names are limited to IFNAMSIZ-1 characters.
int interface_index(const std::string& name, std::error_code& ec) noexcept;

}  // namespace cgw::can
