// The simulator's end of the serial line: a pseudo-terminal in raw mode (so nothing is echoed
// back as a command), optionally with a symlink that always points at the current slave. The
// master is non-blocking; while no reader has the slave open nothing is written, as a device
// talking into an unplugged cable is not heard.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cgw::sim {

class PtyDevice {
 public:
  // Opens a pty and points `link` (if any) at its slave, replacing an older symlink atomically.
  // Throws std::system_error (with the errno text) when it cannot, or when `link` exists and is
  // not a symlink.
  explicit PtyDevice(std::optional<std::string> link);
  ~PtyDevice();
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;

  const std::string& slave_path() const noexcept { return slave_path_; }
  int fd() const noexcept { return master_; }

  bool reader_attached() const noexcept;  // a process has the slave open
  // Writes all of `bytes` unless no reader is attached or the pty's buffer is full; returns
  // whether everything was written.
  bool write_all(std::string_view bytes) noexcept;
  // Whatever the host has sent (empty if nothing).
  std::string read_available();

  // Removes the symlink (if it still points at this pty) without closing: used at exit.
  void remove_link() noexcept;

 private:
  int master_ = -1;
  std::string slave_path_;
  std::optional<std::string> link_;
};

}  // namespace cgw::sim
