// Runs build/bin/compass-sim as a child process for end-to-end tests: its stdout lines are
// collected with their arrival times (the first is the pty slave path, later ones the new path
// after a simulated disconnect); SIGTERM and wait on destruction.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace cgw::serial::test {

class SimProcess {
 public:
  explicit SimProcess(const std::vector<std::string>& args);
  ~SimProcess();
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;

  struct Line {
    std::string text;
    std::chrono::steady_clock::time_point at;
  };
  // The n-th (0-based) stdout line, waiting for it up to `timeout`.
  std::optional<Line> line(std::size_t n, std::chrono::milliseconds timeout);
  // Waits for the process to end by itself (--duration); returns its exit status.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);

 private:
  void read_stdout();

  int pid_ = -1;
  int stdout_fd_ = -1;
  std::thread reader_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Line> lines_;
  bool eof_ = false;
  std::optional<int> exit_status_;
};

std::string compass_sim_path();

}  // namespace cgw::serial::test
