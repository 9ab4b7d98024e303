// A pseudo-terminal driven by a test as "the device": the test writes to the master what a
// compass would send and reads what the reader sent it. Raw mode; the slave is reachable
// through a symlink that a later TestPty can take over (a device that comes back).
#pragma once

#include <chrono>
#include <string>
#include <string_view>

namespace cgw::serial::test {

class TestPty {
 public:
  explicit TestPty(const std::string& link);
  ~TestPty();
  TestPty(const TestPty&) = delete;
  TestPty& operator=(const TestPty&) = delete;

  void write(std::string_view bytes);  // all of it, waiting if the pty is full
  std::string read_for(std::chrono::milliseconds duration);  // what the host sent meanwhile
  void close();  // the device goes away: master closed, link removed
  const std::string& slave_path() const { return slave_; }

 private:
  int master_ = -1;
  std::string slave_;
  std::string link_;
};

// A fresh directory under /tmp, removed with its contents by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace cgw::serial::test
