// Watches the directory of a device path with inotify and calls back when the path is created,
// moved into place (an atomically replaced symlink) or changes attributes (udev fixing the
// permissions of a new /dev/ttyUSB0). Only a hint for the reconnect logic: when inotify is not
// available, or the directory itself disappears, the reader still reconnects by backoff.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <system_error>

#include <boost/asio/io_context.hpp>

namespace cgw::serial {

class DevicePathWatch {
 public:
  DevicePathWatch(boost::asio::io_context& io, const std::string& device_path,
                  std::function<void()> on_appeared);
  ~DevicePathWatch();
  DevicePathWatch(const DevicePathWatch&) = delete;
  DevicePathWatch& operator=(const DevicePathWatch&) = delete;

  bool active() const noexcept;
  std::error_code error() const noexcept;  // why it is not active

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace cgw::serial
