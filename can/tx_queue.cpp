#include "can/tx_queue.hpp"

#include <algorithm>

namespace cgw::can {

TxQueue::TxQueue(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {
  entries_.reserve(capacity_);
}

PushResult TxQueue::push(const can_frame& f, TxClass cls) noexcept {
  if (cls == TxClass::periodic) {
    const auto same = std::find_if(entries_.begin(), entries_.end(), [&f](const Entry& e) {
      return e.cls == TxClass::periodic && e.frame.can_id == f.can_id;
    });
    if (same != entries_.end()) {
      same->frame = f;
      ++counters_.replaced;
      return PushResult::replaced;
    }
  }
  PushResult result = PushResult::queued;
  if (entries_.size() >= capacity_) {
    const auto oldest_periodic = std::find_if(entries_.begin(), entries_.end(), [](const Entry& e) {
      return e.cls == TxClass::periodic;
    });
    if (oldest_periodic == entries_.end()) {
      ++(cls == TxClass::periodic ? counters_.refused_periodic : counters_.refused_must_deliver);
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
