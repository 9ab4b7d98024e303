// The NETLINK_ROUTE socket through which the transport asks the kernel about its interface: one
// RTM_GETLINK for an interface index per request, its answer decoded by
// can/netlink_link_report.hpp (up or not, kind, the CAN controller's state and error counters).
// Nothing here blocks the io thread except wait_readable()/query(), which are for start-up and
// tests: the kernel answers an RTM_GETLINK for one index inside the send call, so the reply is
// normally readable at once, and otherwise async_wait() says when.
//
// Errors are values. A reply to an earlier request (after a timeout) is told apart by its
// sequence number and comes back as LinkReplyKind::unrelated. One instance per transport, used
// on its executor's thread.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <system_error>
#include <utility>

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/generic/raw_protocol.hpp>

#include "can/netlink_link_report.hpp"

namespace cgw::can {

class LinkQuery {
 public:
  explicit LinkQuery(boost::asio::any_io_executor ex) : socket_(std::move(ex)) {}

  std::error_code open() noexcept;
  void close() noexcept;
  bool is_open() const noexcept { return socket_.is_open(); }

  // Sends RTM_GETLINK for `index` without blocking: {} or the errno.
  std::error_code send_request(int index) noexcept;
  // One datagram, read without blocking: nullopt when none is waiting. A failed read comes back
  // as kind `error` with its errno; a datagram larger than the buffer as `malformed`.
  std::optional<LinkReply> receive() noexcept;

  // Blocks up to `limit` until a datagram is readable (start-up and tests only).
  bool wait_readable(std::chrono::milliseconds limit) noexcept;
  // send_request + wait for its answer (start-up and tests only); ETIMEDOUT as kind `error`.
  LinkReply query(int index, std::chrono::milliseconds limit) noexcept;

  template <class Handler>
  void async_wait(Handler&& h) {
    socket_.async_wait(boost::asio::socket_base::wait_read, std::forward<Handler>(h));
  }

 private:
  boost::asio::generic::raw_protocol::socket socket_;
  std::uint32_t seq_ = 0;
  // Big enough for an RTM_NEWLINK of a CAN device with statistics skipped (about 900 bytes on
  // Linux 6.1); allocated once with the transport.
  alignas(4) std::array<std::uint8_t, 8192> buffer_{};
};

}  // namespace cgw::can
