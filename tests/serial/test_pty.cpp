#include "tests/serial/test_pty.hpp"

#include <array>
#include <cerrno>
#include <fcntl.h>
#include <filesystem>
#include <poll.h>
#include <pty.h>
#include <stdexcept>
#include <system_error>
#include <termios.h>
#include <thread>
#include <unistd.h>

namespace cgw::serial::test {

TestPty::TestPty(const std::string& link) : link_(link) {
  int slave = -1;
  std::array<char, 128> name{};
  if (::openpty(&master_, &slave, name.data(), nullptr, nullptr) != 0) {
    throw std::system_error(errno, std::system_category(), "openpty");
  }
  slave_ = name.data();
  termios t{};
  ::tcgetattr(slave, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(slave, TCSANOW, &t);
  ::close(slave);
  const std::string tmp = link_ + ".new";
  ::unlink(tmp.c_str());
  if (::symlink(slave_.c_str(), tmp.c_str()) != 0 || ::rename(tmp.c_str(), link_.c_str()) != 0) {
    throw std::system_error(errno, std::system_category(), "symlink " + link_);
  }
}

TestPty::~TestPty() {
  close();
}

void TestPty::close() {
  if (master_ < 0) return;
  ::unlink(link_.c_str());
  ::close(master_);
  master_ = -1;
}

void TestPty::write(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(master_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      throw std::system_error(errno, std::system_category(), "write pty");
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

std::string TestPty::read_for(std::chrono::milliseconds duration) {
  std::string out;
  const auto end = std::chrono::steady_clock::now() + duration;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{master_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    if ((p.revents & POLLIN) == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // POLLHUP: no reader yet
      continue;
    }
    std::array<char, 512> buf{};
    const ssize_t n = ::read(master_, buf.data(), buf.size());
    if (n > 0) out.append(buf.data(), static_cast<std::size_t>(n));
  }
  return out;
}

TempDir::TempDir() {
  std::string tmpl = "/tmp/cgw-serial-XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw std::system_error(errno, std::system_category(), "mkdtemp");
  }
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace cgw::serial::test
