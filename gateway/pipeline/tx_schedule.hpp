// The periodic transmit schedule of the gateway, as a table: message, period, enabled. Pure:
// the caller passes `now` and sends what is due. Deadlines advance by whole periods (no drift);
// after a stall longer than a period the schedule restarts from `now` instead of bursting.
// CalibrationStatus is not in this table: the calibration session owns its schedule (2 Hz while
// a calibration runs, 0.2 Hz otherwise, and on every change). CalibrationResult and
// GatewayCommandAck are sent on events.
#pragma once

#include <chrono>
#include <vector>

#include "can/id_scheme.hpp"
#include "gateway/serial/compass_sample.hpp"

namespace cgw::gateway {

using Clock = serial::Clock;

// Key: what identifies a message in the profile's table (the native MessageKind, a PGN, ...).
template <class Key>
struct BasicTxPeriod {
  Key kind;
  Clock::duration period;
  bool enabled = true;
};

template <class Key>
class BasicTxSchedule {
 public:
  // The first frame of each message goes out one period after `start`.
  BasicTxSchedule(std::vector<BasicTxPeriod<Key>> table, Clock::time_point start) {
    for (const auto& p : table) {
      if (p.enabled && p.period > Clock::duration::zero())
        entries_.push_back({p, start + p.period});
    }
  }

  // Calls send(key) for each message due at `now`, in table order; their deadlines advance.
  // A callback rather than a list: it runs on every tick, and the tick allocates nothing.
  template <class Send>
  void for_each_due(Clock::time_point now, Send&& send) {
    for (Entry& e : entries_) {
      if (now < e.next) continue;
      e.next += e.spec.period;
      if (e.next <= now) e.next = now + e.spec.period;  // stalled for more than a period: no burst
      send(e.spec.kind);
    }
  }

  // The same as a list (tests, and callers off the per-tick path).
  std::vector<Key> due(Clock::time_point now) {
    std::vector<Key> out;
    for_each_due(now, [&out](const Key& k) { out.push_back(k); });
    return out;
  }

  // When the next message falls due (for the one timer that drives the schedule).
  Clock::time_point next_deadline() const noexcept {
    Clock::time_point best = Clock::time_point::max();
    for (const Entry& e : entries_) {
      if (e.next < best) best = e.next;
    }
    return best;
  }

 private:
  struct Entry {
    BasicTxPeriod<Key> spec;
    Clock::time_point next;
  };
  std::vector<Entry> entries_;
};

// The native profile's schedule, keyed by message kind.
using TxPeriod = BasicTxPeriod<can::MessageKind>;
using TxSchedule = BasicTxSchedule<can::MessageKind>;

}  // namespace cgw::gateway
