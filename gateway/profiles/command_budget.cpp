#include "gateway/profiles/command_budget.hpp"

#include <algorithm>

namespace cgw::gateway::profiles {

bool CommandBudget::admit(std::uint16_t source, Clock::time_point now) noexcept {
  if (settings_.rate_per_s <= 0.0) {
    ++admitted_;
    return true;
  }
  Bucket& b = buckets_[std::min<std::size_t>(source, buckets_.size() - 1)];
  const auto burst = static_cast<double>(std::max<std::uint32_t>(settings_.burst, 1));
  if (!b.seen) {
    b.seen = true;
    b.tokens = burst;
    b.refilled = now;
  } else if (now > b.refilled) {
    // A clock that went backwards refills nothing (and cannot mint tokens).
    const double elapsed_s = std::chrono::duration<double>(now - b.refilled).count();
    b.tokens = std::min(burst, b.tokens + elapsed_s * settings_.rate_per_s);
    b.refilled = now;
  }
  if (b.tokens >= 1.0) {
    b.tokens -= 1.0;
    ++admitted_;
    return true;
  }
  ++dropped_;
  return false;
}

}  // namespace cgw::gateway::profiles
