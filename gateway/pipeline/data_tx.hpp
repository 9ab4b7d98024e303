// When a profile's data messages (heading, attitude, field) go out, in either transmit mode
// (gateway/config/gateway_config.hpp TxMode): on_sample — each sample at once through its
// message's OnSampleTx gate (cap, latest wins, liveness); schedule — the fixed ticks of a
// BasicTxSchedule. The profile keeps its other periodic messages (health, counters) on its own
// schedule and asks this for the data messages. Pure; the callbacks avoid building a list per
// sample, so the per-sample path allocates nothing.
#pragma once

#include <algorithm>
#include <vector>

#include "gateway/config/gateway_config.hpp"
#include "gateway/pipeline/on_sample_tx.hpp"
#include "gateway/pipeline/tx_schedule.hpp"

namespace cgw::gateway {

template <class Key>
struct DataTxEntry {
  Key kind;
  Clock::duration period;   // schedule: the tick; on_sample: the shortest long-run interval
  Clock::duration nominal;  // on_sample: the liveness period (the message's DBC cycle time)
  bool enabled = true;
};

template <class Key>
class BasicDataTx {
 public:
  BasicDataTx(TxMode mode, const std::vector<DataTxEntry<Key>>& table, Clock::time_point start)
      : mode_(mode), schedule_(schedule_table(mode, table), start) {
    if (mode != TxMode::on_sample) return;
    for (const auto& e : table) {
      if (e.enabled && e.period > Clock::duration::zero())
        gates_.push_back({e.kind, OnSampleTx({e.period, e.nominal}, start)});
    }
  }

  TxMode mode() const noexcept { return mode_; }

  // A sample has been processed: send(kind) for each message to go out now (on_sample only).
  template <class Send>
  void on_sample(Clock::time_point now, Send&& send) {
    for (Gate& g : gates_) {
      if (g.tx.on_sample(now)) send(g.kind);
    }
  }

  // At next_wakeup(): send(kind) for each message due (schedule ticks; held samples and
  // liveness frames).
  template <class Send>
  void on_tick(Clock::time_point now, Send&& send) {
    schedule_.for_each_due(now, send);
    for (Gate& g : gates_) {
      if (now >= g.tx.next_wakeup() && g.tx.due(now)) send(g.kind);
    }
  }

  Clock::time_point next_wakeup() const noexcept {
    Clock::time_point t = schedule_.next_deadline();
    for (const Gate& g : gates_)
      t = std::min(t, g.tx.next_wakeup());
    return t;
  }

 private:
  struct Gate {
    Key kind;
    OnSampleTx tx;
  };

  static std::vector<BasicTxPeriod<Key>> schedule_table(TxMode mode,
                                                        const std::vector<DataTxEntry<Key>>& t) {
    std::vector<BasicTxPeriod<Key>> out;
    if (mode != TxMode::schedule) return out;
    for (const auto& e : t)
      out.push_back({e.kind, e.period, e.enabled});
    return out;
  }

  TxMode mode_;
  BasicTxSchedule<Key> schedule_;
  std::vector<Gate> gates_;
};

}  // namespace cgw::gateway
