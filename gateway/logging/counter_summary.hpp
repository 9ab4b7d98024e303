// Per-interval summaries of the events that can come by the thousand (commands refused or over
// budget, frames the kernel dropped, error frames, rejected serial lines), so that the log says
// "3412 command frames over budget in the last 10 s" once instead of one line per frame: a flood
// must not be amplified into the journal (issue 11, item 3). State changes are logged where they
// happen; this is only for counts. Pure: cumulative counters and `now` in, lines out.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cgw::gateway {

// Cumulative counts since start-up (they only grow).
struct SummaryCounters {
  std::uint64_t commands_rejected = 0;        // answered with a Result other than Ok
  std::uint64_t commands_dropped_budget = 0;  // over their sender's budget, not answered
  std::uint64_t can_rx_dropped_kernel = 0;    // SO_RXQ_OVFL
  std::uint64_t can_error_frames = 0;         // any sender's CAN_ERR_FLAG frames
  std::uint64_t can_frames_dropped = 0;       // our frames not sent
  std::uint64_t serial_lines_rejected = 0;
};

class CounterSummary {
 public:
  using Clock = std::chrono::steady_clock;

  explicit CounterSummary(std::chrono::seconds interval = std::chrono::seconds(10)) noexcept
      : interval_(interval) {}

  // Once per interval: one line per counter that grew since the previous summary (none when
  // nothing did). The first call only takes the starting point.
  std::vector<std::string> due(const SummaryCounters& c, Clock::time_point now);

 private:
  std::chrono::seconds interval_;
  std::optional<Clock::time_point> last_;
  SummaryCounters at_last_{};
};

}  // namespace cgw::gateway
