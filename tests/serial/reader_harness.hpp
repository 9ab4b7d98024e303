// Runs a SerialReader on its own io_context thread and records what it reports, for the pty and
// simulator tests.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include "gateway/serial/serial_reader.hpp"

namespace cgw::serial::test {

using SteadyClock = std::chrono::steady_clock;

inline double ms_between(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

class ReaderHarness {
 public:
  explicit ReaderHarness(ReaderConfig config) {
    ReaderCallbacks cb;
    cb.on_sample = [this](const CompassSample& s) {
      std::lock_guard lock(mutex_);
      samples_.push_back(s);
      changed_.notify_all();
    };
    cb.on_state = [this](const LinkStateChange& c) {
      std::lock_guard lock(mutex_);
      states_.push_back({c.state, SteadyClock::now(), c.cause});
      changed_.notify_all();
    };
    cb.on_heading_source = [this](const HeadingSourceEvent& e) {
      std::lock_guard lock(mutex_);
      heading_events_.push_back(e);
      changed_.notify_all();
    };
    reader_ = std::make_unique<SerialReader>(io_, std::move(config), std::move(cb));
    thread_ = std::thread([this] { io_.run(); });
    reader_->start();
  }

  ~ReaderHarness() {
    reader_->stop();
    work_.reset();
    thread_.join();
    reader_.reset();
  }

  struct StateEvent {
    LinkState state;
    SteadyClock::time_point at;
    std::error_code cause;
  };

  // Waits until `pred` holds (checked under the lock) or the timeout passes.
  bool wait(const std::function<bool()>& pred,
            std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, pred);
  }

  // Waits for the n-th (1-based) report of `state`; returns when it came.
  std::optional<SteadyClock::time_point> wait_state(
      LinkState state, int nth = 1,
      std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    std::optional<SteadyClock::time_point> at;
    wait(
        [&] {
          int n = 0;
          for (const StateEvent& e : states_) {
            if (e.state == state && ++n == nth) {
              at = e.at;
              return true;
            }
          }
          return false;
        },
        timeout);
    return at;
  }

  std::size_t sample_count() {
    std::lock_guard lock(mutex_);
    return samples_.size();
  }
  std::vector<CompassSample> samples() {
    std::lock_guard lock(mutex_);
    return samples_;
  }
  std::vector<StateEvent> states() {
    std::lock_guard lock(mutex_);
    return states_;
  }
  std::vector<HeadingSourceEvent> heading_events() {
    std::lock_guard lock(mutex_);
    return heading_events_;
  }
  SerialReader& reader() { return *reader_; }

 private:
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_{
      io_.get_executor()};
  std::recursive_mutex mutex_;  // predicates of wait() use the accessors below
  std::condition_variable_any changed_;
  std::vector<CompassSample> samples_;
  std::vector<StateEvent> states_;
  std::vector<HeadingSourceEvent> heading_events_;
  std::unique_ptr<SerialReader> reader_;
  std::thread thread_;
};

}  // namespace cgw::serial::test
