// The diagnostic trouble codes the gateway's J1939 profile reports in DM1/DM2 (docs/j1939.md,
// "DTCs"): one per fault condition, with its SPN (J1939's proprietary range 520192..524287: no
// standard SPN describes a compass), its J1939-73 FMI and its words. The gateway raises them
// (gateway/profiles/dtc_tracker.hpp); compass-ctl reads them back from DM1. Pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace cgw::can::j1939 {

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
  // The integrity monitors (gateway/pipeline/integrity_messages.hpp, IntegrityConditions):
  mount_shift_suspected,  // SPN 520197 FMI 13: the mount moved since the calibration
  estimates_disagree,     // SPN 520197 FMI 2: magnetic and tilt estimates of the mount differ
  field_disturbed,        // SPN 520198 FMI 2: the field deviates from the calibrated one
};
inline constexpr std::size_t kFaultCount = 11;

struct FaultCode {
  std::uint32_t spn;
  std::uint8_t fmi;
  std::string_view text;
};

// The SPN/FMI and the words for each fault.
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
    case Fault::mount_shift_suspected:
      return {520197, 13, "mount shift suspected: the calibration no longer fits"};
    case Fault::estimates_disagree:
      return {520197, 2, "magnetic and tilt estimates of the mount disagree"};
    case Fault::field_disturbed:
      return {520198, 2, "magnetic field disturbed: heading degraded"};
  }
  return {0, 0, ""};
}

// The fault a DTC reports, nullopt for a DTC that is not one of the gateway's.
constexpr std::optional<Fault> fault_of(std::uint32_t spn, std::uint8_t fmi) noexcept {
  for (std::size_t i = 0; i < kFaultCount; ++i) {
    const auto f = static_cast<Fault>(i);
    if (fault_code(f).spn == spn && fault_code(f).fmi == fmi) return f;
  }
  return std::nullopt;
}

}  // namespace cgw::can::j1939
