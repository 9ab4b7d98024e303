// Send-on-sample for one data message (tx_mode = on-sample, docs/can-protocol.md "When data
// messages are sent"): a new sample goes out at once, so the latency is the processing; a cap
// keeps the message's long-run rate at or below `max_rate`, and when nothing fresh arrives for
// a nominal period a not-available frame still goes out, so receivers keep seeing liveness.
//
// The cap is the generic cell rate algorithm: a sample is sent at once if it conforms, else it is
// held and sent when it does; a newer sample replaces a held one (the latest wins, as decimation
// should). Its burst tolerance is one period or 100 ms, whichever is longer: a burst of two at
// 10 Hz, of eleven at 100 Hz. That absorbs the compass's own jitter (a 10 Hz device whose lines
// come 95 and 105 ms apart, capped at 10 Hz, still has every line sent on arrival) and a stall of
// the reader of up to 100 ms (the lines queued meanwhile arrive in one read and all go out, issue
// 12's 100 % at 100 Hz), while over any window W no more than (W + tolerance) × rate + 1 frames
// leave. 100 ms of frames at the maximum rate (100 Hz) is 1.4 ms of a 1 Mbit/s bus.
// Liveness: the first not-available frame one and a half nominal periods after the last frame
// (a late sample is not pre-empted by its own not-available frame), then one per nominal period.
// Pure: `now` is injected; no allocation.
#pragma once

#include <algorithm>
#include <chrono>

#include "gateway/serial/compass_sample.hpp"

namespace cgw::gateway {

struct OnSampleTxSettings {
  serial::Clock::duration min_interval;  // 1 / the maximum rate
  serial::Clock::duration nominal;       // the message's nominal period (its DBC cycle time)
};

class OnSampleTx {
 public:
  using Clock = serial::Clock;

  OnSampleTx(OnSampleTxSettings s, Clock::time_point start) noexcept
      : min_interval_(std::max(s.min_interval, Clock::duration::zero())),
        tolerance_(std::max(min_interval_, kBurstWindow)),
        liveness_(std::max(s.nominal, min_interval_)),
        tat_(start),
        last_sent_(start) {}

  // A new sample is ready: true = send the message now; false = it is held (next_wakeup()).
  bool on_sample(Clock::time_point now) noexcept {
    if (conforms(now)) {
      sent(now, true);
      return true;
    }
    pending_ = true;
    return false;
  }

  // Call at next_wakeup(): true = send the message now (the held sample, or not-available).
  bool due(Clock::time_point now) noexcept {
    const bool fresh = pending_;
    if (fresh ? conforms(now) : now >= liveness_deadline()) {
      sent(now, fresh);
      return true;
    }
    return false;
  }

  Clock::time_point next_wakeup() const noexcept {
    return pending_ ? tat_ - tolerance_ : liveness_deadline();
  }

  bool holding() const noexcept { return pending_; }

 private:
  static constexpr Clock::duration kBurstWindow = std::chrono::milliseconds(100);

  bool conforms(Clock::time_point now) const noexcept { return now >= tat_ - tolerance_; }
  void sent(Clock::time_point now, bool fresh) noexcept {
    tat_ = std::max(tat_, now) + min_interval_;
    pending_ = false;
    streak_ = !fresh;
    last_sent_ = now;
  }
  Clock::time_point liveness_deadline() const noexcept {
    // One and a half periods after a frame, then whole periods while nothing fresh comes.
    return last_sent_ + liveness_ + (streak_ ? Clock::duration::zero() : liveness_ / 2);
  }

  Clock::duration min_interval_;
  Clock::duration tolerance_;  // how far ahead of the cap a frame may be: the burst
  Clock::duration liveness_;
  Clock::time_point tat_;  // theoretical arrival time of the next conforming frame
  Clock::time_point last_sent_;
  bool pending_ = false;
  bool streak_ = false;  // the last frame was a liveness (not-available) frame
};

}  // namespace cgw::gateway
