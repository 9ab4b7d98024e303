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

namespace cgw::gateway::profiles {

// The gateway's fault conditions, each one DTC (docs/j1939.md has the table).
enum class Fault : std::uint8_t {
  compass_disconnected,  // SPN 520192 FMI 5: the serial device is gone
  compass_no_data,       // SPN 520192 FMI 9: connected, but no valid sample in time
  compass_fault,         // SPN 520193 FMI 12: the device flags its own reading unusable
  calibration_file_bad,  // SPN 520194 FMI 2: the calibration file is corrupt or unreadable
  calibration_other,     // SPN 520194 FMI 13: the calibration file belongs to another compass
  no_calibration,        // SPN 520195 FMI 13: uncompensated, or the calibration is stale
  calibration_poor,      // SPN 520195 FMI 2: the active calibration is of Poor quality
  can_tx_dropping,       // SPN 520196 FMI 9: CAN frames were dropped in the last second
};
inline constexpr std::size_t kFaultCount = 8;

struct FaultCode {
  std::uint32_t spn;
  std::uint8_t fmi;
  std::string_view text;
};

// The SPN/FMI and the words for each fault. Proprietary SPNs from J1939's 520192..524287 range:
// no standard SPN describes a compass.
constexpr FaultCode fault_code(Fault f) noexcept {
  switch (f) {
    case Fault::compass_disconnected:
      return {520192, 5, "compass disconnected"};
    case Fault::compass_no_data:
      return {520192, 9, "compass sends no valid data"};
    case Fault::compass_fault:
      return {520193, 12, "compass reports a fault"};
    case Fault::calibration_file_bad:
      return {520194, 2, "calibration file corrupt"};
    case Fault::calibration_other:
      return {520194, 13, "calibration file of another compass"};
    case Fault::no_calibration:
      return {520195, 13, "no calibration, or calibration stale"};
    case Fault::calibration_poor:
      return {520195, 2, "calibration of poor quality"};
    case Fault::can_tx_dropping:
      return {520196, 9, "CAN transmission dropping frames"};
  }
  return {0, 0, ""};
}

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
