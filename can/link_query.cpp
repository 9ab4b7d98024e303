#include "can/link_query.hpp"

#include <cerrno>
#include <poll.h>

#include <linux/netlink.h>
#include <sys/socket.h>

namespace cgw::can {
namespace {

std::error_code last_errno() noexcept {
  return {errno, std::generic_category()};
}

}  // namespace

std::error_code LinkQuery::open() noexcept {
  close();
  boost::system::error_code ec;
  socket_.open(boost::asio::generic::raw_protocol(AF_NETLINK, NETLINK_ROUTE), ec);
  if (!ec) socket_.non_blocking(true, ec);
  if (ec) {
    close();
    return {ec.value(), std::generic_category()};
  }
  return {};
}

void LinkQuery::close() noexcept {
  boost::system::error_code ignored;
  socket_.close(ignored);
}

std::error_code LinkQuery::send_request(int index) noexcept {
  if (!socket_.is_open()) return std::make_error_code(std::errc::bad_file_descriptor);
  std::array<std::uint8_t, kLinkRequestSize> req{};
  encode_link_request(req, index, ++seq_);
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;  // nl_pid 0: the kernel
  const ssize_t n = ::sendto(socket_.native_handle(), req.data(), req.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&kernel), sizeof kernel);
  if (n < 0) return last_errno();
  if (static_cast<std::size_t>(n) != req.size()) return std::make_error_code(std::errc::io_error);
  return {};
}

std::optional<LinkReply> LinkQuery::receive() noexcept {
  if (!socket_.is_open()) return std::nullopt;
  // MSG_TRUNC: netlink returns the datagram's real length, so a cut reply is recognised.
  const ssize_t n =
      ::recv(socket_.native_handle(), buffer_.data(), buffer_.size(), MSG_DONTWAIT | MSG_TRUNC);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return std::nullopt;
    LinkReply r;
    r.kind = LinkReplyKind::error;
    r.error = errno;
    return r;
  }
  if (static_cast<std::size_t>(n) > buffer_.size()) return LinkReply{};  // malformed
  return decode_link_reply(
      std::span<const std::uint8_t>(buffer_.data(), static_cast<std::size_t>(n)), seq_);
}

bool LinkQuery::wait_readable(std::chrono::milliseconds limit) noexcept {
  if (!socket_.is_open()) return false;
  pollfd p{socket_.native_handle(), POLLIN, 0};
  const int rc = ::poll(&p, 1, static_cast<int>(limit.count()));
  return rc > 0;
}

LinkReply LinkQuery::query(int index, std::chrono::milliseconds limit) noexcept {
  LinkReply failed;
  failed.kind = LinkReplyKind::error;
  if (const std::error_code ec = send_request(index)) {
    failed.error = ec.value();
    return failed;
  }
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (;;) {
    if (const auto r = receive(); r && r->kind != LinkReplyKind::unrelated) return *r;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !wait_readable(left)) break;
  }
  failed.error = ETIMEDOUT;
  return failed;
}

}  // namespace cgw::can
