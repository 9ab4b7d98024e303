#include "can/tx_queue.hpp"

#include <algorithm>

#include "can/signal_spec.hpp"

namespace cgw::can {

TxQueue::TxQueue(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {
  entries_.reserve(capacity_);
}

namespace {

bool is_periodic(TxClass c) noexcept {
  return c == TxClass::periodic || c == TxClass::periodic_paged;
}

// Whether a waiting frame `e` is a stale copy of `f`, which then replaces it.
bool superseded_by(const TxFrame& e, const can_frame& f, TxClass cls) noexcept {
  if (e.cls != cls || e.frame.can_id != f.can_id) return false;
  if (cls == TxClass::periodic) return true;
  if (cls != TxClass::periodic_paged) return false;
  return e.frame.len > 0 && f.len > 0 &&
         (e.frame.data[0] & kMultiplexorMask) == (f.data[0] & kMultiplexorMask);
}

}  // namespace

PushResult TxQueue::push(const can_frame& f, TxClass cls) noexcept {
  if (is_periodic(cls)) {
    const auto same = std::find_if(entries_.begin(), entries_.end(),
                                   [&](const Entry& e) { return superseded_by(e, f, cls); });
    if (same != entries_.end()) {
      same->frame = f;
      ++counters_.replaced;
      return PushResult::replaced;
    }
  }
  PushResult result = PushResult::queued;
  if (entries_.size() >= capacity_) {
    const auto oldest_periodic = std::find_if(entries_.begin(), entries_.end(),
                                              [](const Entry& e) { return is_periodic(e.cls); });
    if (oldest_periodic == entries_.end()) {
      ++(is_periodic(cls) ? counters_.refused_periodic : counters_.refused_must_deliver);
      return PushResult::refused;
    }
    entries_.erase(oldest_periodic);
    ++counters_.evicted;
    result = PushResult::queued_after_eviction;
  }
  entries_.push_back(Entry{f, cls});  // within the reserved capacity: no allocation
  return result;
}

void TxQueue::pop_front(std::size_t n) noexcept {
  const auto k = static_cast<std::ptrdiff_t>(std::min(n, entries_.size()));
  entries_.erase(entries_.begin(), entries_.begin() + k);
}

}  // namespace cgw::can
