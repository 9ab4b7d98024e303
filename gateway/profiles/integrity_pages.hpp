// When a profile sends the CompassIntegrity pages (can/message_catalog.hpp: Mount, Tilt,
// Disturbance, one page per frame): every page at the message's cycle (the profile's periodic
// table), the pages whose state changed at once (on_integrity), and the Disturbance page also at
// the fast cycle while the field is disturbed, so that the heading's 1-sigma and the deviations
// are followed closely while they matter. This is the fast-cycle clock; the profile encodes the
// pages in its network's frames. Pure: the report and `now` in.
#pragma once

#include <chrono>
#include <optional>

#include "gateway/pipeline/integrity_monitor.hpp"

namespace cgw::gateway::profiles {

// Which pages to send.
struct IntegrityPages {
  bool mount = true;
  bool tilt = true;
  bool disturbance = true;

  // The pages a state change is carried on (EstimatesDisagree is on the Tilt page).
  static constexpr IntegrityPages changed(const IntegrityChanges& c) noexcept {
    return {c.mount_state, c.disagreement, c.disturbance};
  }
  static constexpr IntegrityPages disturbance_only() noexcept { return {false, false, true}; }
};

class DisturbancePageCycle {
 public:
  using Clock = std::chrono::steady_clock;

  explicit DisturbancePageCycle(Clock::duration fast_cycle) noexcept : fast_cycle_(fast_cycle) {}

  // `pages` of report `r` are being sent now (periodic, on change or on request): a Disturbance
  // page restarts the fast cycle.
  void sent(const IntegrityReport& r, IntegrityPages pages, Clock::time_point now) noexcept {
    disturbed_ = r.disturbance.disturbed;
    if (pages.disturbance) next_ = now + fast_cycle_;
  }

  // At a tick: whether the Disturbance page is due (disturbed, and a fast cycle since the last).
  bool due(const IntegrityReport& r, Clock::time_point now) noexcept {
    disturbed_ = r.disturbance.disturbed;
    return disturbed_ && now >= next_;
  }

  // The next time due() may say yes; none while the field is as calibrated.
  std::optional<Clock::time_point> next_wakeup() const noexcept {
    if (!disturbed_) return std::nullopt;
    return next_;
  }

 private:
  Clock::duration fast_cycle_;
  bool disturbed_ = false;
  Clock::time_point next_{};
};

}  // namespace cgw::gateway::profiles
