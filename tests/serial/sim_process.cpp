#include "tests/serial/sim_process.hpp"

#include <array>
#include <cerrno>
#include <csignal>
#include <spawn.h>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

#include <sys/wait.h>

#include "tests/support/test_paths.hpp"

extern char** environ;

namespace cgw::serial::test {

std::string compass_sim_path() {
  return cgw::test::binary_dir() + "/bin/compass-sim";
}

SimProcess::SimProcess(const std::vector<std::string>& args) {
  std::array<int, 2> pipe_fds{};
  if (::pipe(pipe_fds.data()) != 0) throw std::system_error(errno, std::system_category(), "pipe");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  std::vector<std::string> argv_storage;
  if (!cgw::test::program_emulator().empty()) argv_storage.push_back(cgw::test::program_emulator());
  argv_storage.push_back(compass_sim_path());
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = ::posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (rc != 0) {
    ::close(pipe_fds[0]);
    throw std::system_error(rc, std::system_category(), "spawn " + argv_storage[0]);
  }
  stdout_fd_ = pipe_fds[0];
  reader_ = std::thread([this] { read_stdout(); });
}

SimProcess::~SimProcess() {
  if (!exit_status_) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  reader_.join();
  ::close(stdout_fd_);
}

void SimProcess::read_stdout() {
  std::string partial;
  std::array<char, 256> buf{};
  while (true) {
    const ssize_t n = ::read(stdout_fd_, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    partial.append(buf.data(), static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = partial.find('\n')) != std::string::npos) {
      std::lock_guard lock(mutex_);
      lines_.push_back({partial.substr(0, nl), std::chrono::steady_clock::now()});
      partial.erase(0, nl + 1);
      changed_.notify_all();
    }
  }
  std::lock_guard lock(mutex_);
  eof_ = true;
  changed_.notify_all();
}

std::optional<SimProcess::Line> SimProcess::line(std::size_t n, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return lines_.size() > n || eof_; });
  if (lines_.size() > n) return lines_[n];
  return std::nullopt;
}

std::optional<int> SimProcess::wait_exit(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    const int r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_status_;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return std::nullopt;
}

}  // namespace cgw::serial::test
