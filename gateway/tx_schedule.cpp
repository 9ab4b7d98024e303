#include "gateway/tx_schedule.hpp"

namespace cgw::gateway {

TxSchedule::TxSchedule(std::vector<TxPeriod> table, Clock::time_point start) {
  for (const TxPeriod& p : table) {
    if (p.enabled && p.period > Clock::duration::zero()) entries_.push_back({p, start + p.period});
  }
}

std::vector<can::MessageKind> TxSchedule::due(Clock::time_point now) {
  std::vector<can::MessageKind> out;
  for (Entry& e : entries_) {
    if (now < e.next) continue;
    out.push_back(e.spec.kind);
    e.next += e.spec.period;
    if (e.next <= now) e.next = now + e.spec.period;  // stalled for more than a period: no burst
  }
  return out;
}

Clock::time_point TxSchedule::next_deadline() const noexcept {
  Clock::time_point best = Clock::time_point::max();
  for (const Entry& e : entries_) {
    if (e.next < best) best = e.next;
  }
  return best;
}

}  // namespace cgw::gateway
