#include "tools/compass-sim/pty_device.hpp"

#include <array>
#include <cerrno>
#include <fcntl.h>
#include <filesystem>
#include <poll.h>
#include <pty.h>
#include <system_error>
#include <termios.h>
#include <unistd.h>

namespace cgw::sim {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::system_error(errno, std::system_category(), what);
}

}  // namespace

PtyDevice::PtyDevice(std::optional<std::string> link) : link_(std::move(link)) {
  int slave = -1;
  std::array<char, 128> name{};
  if (::openpty(&master_, &slave, name.data(), nullptr, nullptr) != 0) fail("openpty");
  slave_path_ = name.data();
  termios t{};
  if (::tcgetattr(slave, &t) == 0) {
    ::cfmakeraw(&t);
    ::tcsetattr(slave, TCSANOW, &t);
  }
  ::close(slave);  // the reader opens its own; until then the master sees POLLHUP
  const int flags = ::fcntl(master_, F_GETFL);
  if (flags < 0 || ::fcntl(master_, F_SETFL, flags | O_NONBLOCK) != 0) fail("fcntl O_NONBLOCK");
  if (::fcntl(master_, F_SETFD, FD_CLOEXEC) != 0) fail("fcntl FD_CLOEXEC");

  if (link_) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(*link_, ec);
    if (fs::exists(st) && !fs::is_symlink(st)) {
      errno = EEXIST;
      fail("--link " + *link_ + " exists and is not a symlink");
    }
    const std::string tmp = *link_ + ".tmp" + std::to_string(::getpid());
    ::unlink(tmp.c_str());
    if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0) fail("symlink " + tmp);
    if (::rename(tmp.c_str(), link_->c_str()) != 0) {
      ::unlink(tmp.c_str());
      fail("rename " + tmp + " -> " + *link_);
    }
  }
}

PtyDevice::~PtyDevice() {
  remove_link();
  if (master_ >= 0) ::close(master_);
}

void PtyDevice::remove_link() noexcept {
  if (!link_) return;
  std::array<char, 256> target{};
  const ssize_t n = ::readlink(link_->c_str(), target.data(), target.size() - 1);
  if (n > 0 && std::string_view(target.data(), static_cast<std::size_t>(n)) == slave_path_) {
    ::unlink(link_->c_str());
  }
  link_.reset();
}

bool PtyDevice::reader_attached() const noexcept {
  pollfd p{master_, POLLOUT, 0};
  if (::poll(&p, 1, 0) < 0) return false;
  return (p.revents & POLLHUP) == 0;
}

bool PtyDevice::write_all(std::string_view bytes) noexcept {
  if (!reader_attached()) return false;
  while (!bytes.empty()) {
    const ssize_t n = ::write(master_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;  // EAGAIN (nobody reads) or EIO: the rest of the line is lost
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

std::string PtyDevice::read_available() {
  std::string out;
  std::array<char, 256> buf{};
  while (true) {
    const ssize_t n = ::read(master_, buf.data(), buf.size());
    if (n <= 0) break;  // EAGAIN, or EIO while no slave is open
    out.append(buf.data(), static_cast<std::size_t>(n));
  }
  return out;
}

}  // namespace cgw::sim
