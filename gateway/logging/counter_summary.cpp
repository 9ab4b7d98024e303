#include "gateway/logging/counter_summary.hpp"

namespace cgw::gateway {

std::vector<std::string> CounterSummary::due(const SummaryCounters& c, Clock::time_point now) {
  std::vector<std::string> lines;
  if (!last_) {
    last_ = now;
    at_last_ = c;
    return lines;
  }
  if (now - *last_ < interval_) return lines;
  const std::string span =
      " in the last " +
      std::to_string(std::chrono::duration_cast<std::chrono::seconds>(now - *last_).count()) + " s";
  const auto grew = [&](std::uint64_t now_count, std::uint64_t then, const char* what) {
    if (now_count > then) lines.push_back(std::to_string(now_count - then) + " " + what + span);
  };
  grew(c.commands_dropped_budget, at_last_.commands_dropped_budget,
       "CAN command/request frames over their sender's budget, dropped unanswered");
  grew(c.commands_rejected, at_last_.commands_rejected, "CAN commands rejected");
  grew(c.can_rx_dropped_kernel, at_last_.can_rx_dropped_kernel,
       "CAN frames dropped by the kernel (receive queue full)");
  grew(c.can_error_frames, at_last_.can_error_frames, "CAN error frames received");
  grew(c.can_frames_dropped, at_last_.can_frames_dropped, "CAN frames of ours not sent");
  grew(c.serial_lines_rejected, at_last_.serial_lines_rejected, "serial lines rejected");
  last_ = now;
  at_last_ = c;
  return lines;
}

}  // namespace cgw::gateway
