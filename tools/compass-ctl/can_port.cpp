#include "tools/compass-ctl/can_port.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <poll.h>
#include <system_error>
#include <unistd.h>

#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>

namespace cgw::ctl {

CanPort::CanPort(const std::string& iface) {
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "CAN_RAW socket");
  const unsigned index = ::if_nametoindex(iface.c_str());
  if (index == 0) {
    const int e = errno;
    ::close(fd_);
    throw std::system_error(e, std::generic_category(), "CAN interface '" + iface + "'");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
    const int e = errno;
    ::close(fd_);
    throw std::system_error(e, std::generic_category(), "bind to '" + iface + "'");
  }
}

CanPort::~CanPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool CanPort::send(const can_frame& f) {
  return ::write(fd_, &f, sizeof f) == static_cast<ssize_t>(sizeof f);
}

std::optional<can_frame> CanPort::receive(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000.0));
  if (::poll(&p, 1, ms) <= 0) return std::nullopt;  // timeout, or EINTR from a signal
  can_frame f{};
  if (::read(fd_, &f, sizeof f) != static_cast<ssize_t>(sizeof f)) return std::nullopt;
  return f;
}

double monotonic_now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace cgw::ctl
