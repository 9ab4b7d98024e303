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

struct TxPeriod {
  can::MessageKind kind;
  Clock::duration period;
  bool enabled = true;
};

class TxSchedule {
 public:
  // The first frame of each message goes out one period after `start`.
  TxSchedule(std::vector<TxPeriod> table, Clock::time_point start);

  // The messages due at `now`, in table order; their deadlines advance.
  std::vector<can::MessageKind> due(Clock::time_point now);

  // When the next message falls due (for the one timer that drives the schedule).
  Clock::time_point next_deadline() const noexcept;

 private:
  struct Entry {
    TxPeriod spec;
    Clock::time_point next;
  };
  std::vector<Entry> entries_;
};

}  // namespace cgw::gateway
