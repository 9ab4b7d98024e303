#include "gateway/serial/device_path_watch.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <unistd.h>

#include <boost/asio/buffer.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>

#include <sys/inotify.h>

namespace cgw::serial {

struct DevicePathWatch::Impl : std::enable_shared_from_this<Impl> {
  Impl(boost::asio::io_context& io, std::function<void()> cb) : stream(io), on_appeared(cb) {}

  void read() {
    stream.async_read_some(boost::asio::buffer(buffer),
                           [self = shared_from_this()](boost::system::error_code ec,
                                                       std::size_t n) { self->on_read(ec, n); });
  }

  void on_read(boost::system::error_code ec, std::size_t n) {
    if (cancelled) return;
    if (ec) {
      error = std::error_code(ec.value(), std::system_category());
      return;
    }
    bool appeared = false;
    std::size_t at = 0;
    // inotify_event records are variable-length; copy each header out instead of casting.
    while (at + sizeof(inotify_event) <= n) {
      inotify_event ev{};
      std::memcpy(&ev, buffer.data() + at, sizeof ev);
      const char* name = buffer.data() + at + sizeof ev;
      const std::size_t name_len = std::min<std::size_t>(ev.len, n - at - sizeof ev);
      if ((ev.mask & IN_Q_OVERFLOW) != 0) appeared = true;
      if (name_len > 0 && base_name == std::string(name, strnlen(name, name_len))) appeared = true;
      if ((ev.mask & IN_IGNORED) != 0) {
        error = std::make_error_code(std::errc::no_such_file_or_directory);  // directory gone
        return;
      }
      at += sizeof ev + ev.len;
    }
    if (appeared && on_appeared) on_appeared();
    if (!cancelled) read();
  }

  boost::asio::posix::stream_descriptor stream;
  std::function<void()> on_appeared;
  std::string base_name;
  alignas(inotify_event) std::array<char, 4096> buffer{};
  std::error_code error;
  bool cancelled = false;
};

DevicePathWatch::DevicePathWatch(boost::asio::io_context& io, const std::string& device_path,
                                 std::function<void()> on_appeared)
    : impl_(std::make_shared<Impl>(io, std::move(on_appeared))) {
  const std::filesystem::path path(device_path);
  std::string dir = path.parent_path().string();
  if (dir.empty()) dir = ".";
  impl_->base_name = path.filename().string();
  const int fd = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (fd < 0) {
    impl_->error = std::error_code(errno, std::system_category());
    return;
  }
  if (::inotify_add_watch(fd, dir.c_str(), IN_CREATE | IN_MOVED_TO | IN_ATTRIB) < 0) {
    impl_->error = std::error_code(errno, std::system_category());
    ::close(fd);
    return;
  }
  impl_->stream.assign(fd);
  impl_->read();
}

DevicePathWatch::~DevicePathWatch() {
  impl_->cancelled = true;
  impl_->on_appeared = nullptr;
  boost::system::error_code ignored;
  impl_->stream.close(ignored);
}

bool DevicePathWatch::active() const noexcept {
  return impl_->stream.is_open() && !impl_->error;
}

std::error_code DevicePathWatch::error() const noexcept {
  return impl_->error;
}

}  // namespace cgw::serial
