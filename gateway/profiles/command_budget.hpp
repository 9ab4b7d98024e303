// The per-source budget for frames the gateway would answer (commands, requests): a token bucket
// per sender, so that one node flooding the command ID costs a classification and a counter per
// frame instead of a decode, an ack and a log line, and cannot starve the periodic output or
// other senders. The excess is dropped and counted, never queued: a late answer to a flood is
// worth nothing, and a queue would keep the flood's cost going after it stopped (issue 11,
// item 1). Pure: `now` is injected; no allocation (one bucket per possible source address).
//
// Budget (docs/can-protocol.md "Command budget"): `rate_per_s` answers per second per sender
// after a burst of `burst`; defaults 50/s and 20, far above what a tool needs (a calibration
// is a handful of commands) and far below the ~4,000 frames/s of a 500 kbit/s bus.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

namespace cgw::gateway::profiles {

struct CommandBudgetSettings {
  double rate_per_s = 50.0;  // 0: unlimited
  std::uint32_t burst = 20;
};

class CommandBudget {
 public:
  using Clock = std::chrono::steady_clock;

  explicit CommandBudget(CommandBudgetSettings settings = {}) noexcept : settings_(settings) {}

  // May a frame from `source` (0..255, or profiles::kUnaddressedSource) be answered now? Each
  // refusal is counted.
  bool admit(std::uint16_t source, Clock::time_point now) noexcept;

  std::uint64_t admitted() const noexcept { return admitted_; }
  std::uint64_t dropped() const noexcept { return dropped_; }
  const CommandBudgetSettings& settings() const noexcept { return settings_; }

 private:
  struct Bucket {
    double tokens = 0.0;
    Clock::time_point refilled{};
    bool seen = false;
  };

  CommandBudgetSettings settings_;
  std::array<Bucket, 257> buckets_{};  // 256 addresses + the unaddressed sender
  std::uint64_t admitted_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace cgw::gateway::profiles
