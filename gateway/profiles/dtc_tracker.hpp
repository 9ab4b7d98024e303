// The diagnostic trouble codes of the J1939 profile (J1939-73 DM1/DM2): which fault conditions
// hold now, and which held before. Pure: fed the set of conditions at each check, it keeps per
// DTC whether it is active, how often it became active (occurrence count, 1..126, saturating),
// and whether it was active once and is no longer ("previously active", reported by DM2 until
// the gateway restarts; DM3 clearing is not offered). A DTC clears from DM1 as soon as its
// condition goes away.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "can/j1939/gateway_dtcs.hpp"

namespace cgw::gateway::profiles {

// The fault conditions and their SPN/FMI are wire meaning, shared with compass-ctl.
using can::j1939::Fault;
using can::j1939::fault_code;
using can::j1939::FaultCode;
using can::j1939::kFaultCount;

class DtcTracker {
 public:
  using Conditions = std::array<bool, kFaultCount>;

  // The conditions now; returns true when the active set changed.
  bool update(const Conditions& now) noexcept {
    bool changed = false;
    for (std::size_t i = 0; i < kFaultCount; ++i) {
      Entry& e = entries_[i];
      if (now[i] && !e.active) {
        e.active = true;
        if (e.occurrences < 126) ++e.occurrences;
        changed = true;
      } else if (!now[i] && e.active) {
        e.active = false;
        e.previously_active = true;
        changed = true;
      }
    }
    return changed;
  }

  bool active(Fault f) const noexcept { return entries_[index(f)].active; }
  bool previously_active(Fault f) const noexcept {
    const Entry& e = entries_[index(f)];
    return e.previously_active && !e.active;
  }
  std::uint8_t occurrences(Fault f) const noexcept { return entries_[index(f)].occurrences; }
  bool any_active() const noexcept {
    for (const Entry& e : entries_)
      if (e.active) return true;
    return false;
  }

 private:
  struct Entry {
    bool active = false;
    bool previously_active = false;
    std::uint8_t occurrences = 0;
  };
  static constexpr std::size_t index(Fault f) noexcept { return static_cast<std::size_t>(f); }
  std::array<Entry, kFaultCount> entries_{};
};

}  // namespace cgw::gateway::profiles
