// The names of the wire enumerations (can/protocol_enums.hpp) as they appear in the DBC's VAL_
// tables and in decoded output. Each function is an exhaustive switch without a default, so
// adding an enumerator without a name fails the build (-Wswitch -Werror); the catalog builds the
// VAL_ tables by asking these functions for every raw value of a signal, so the tables can never
// miss or invent a value.
#pragma once

#include <cstdint>
#include <string_view>

#include "can/protocol_enums.hpp"

namespace cgw::can {

// Name shown for the not-available raw value of every signal (J1939 "not available").
inline constexpr std::string_view kNotAvailableName = "NotAvailable";

constexpr std::string_view wire_name(Opcode v) noexcept {
  switch (v) {
    case Opcode::start_calibration:
      return "StartCalibration";
    case Opcode::finish_calibration:
      return "FinishCalibration";
    case Opcode::abort_calibration:
      return "AbortCalibration";
    case Opcode::commit_calibration:
      return "CommitCalibration";
    case Opcode::revert_calibration:
      return "RevertCalibration";
    case Opcode::request_status:
      return "RequestStatus";
    case Opcode::set_declination:
      return "SetDeclination";
    case Opcode::adopt_monitor_estimate:
      return "AdoptMonitorEstimate";
  }
  return {};
}

constexpr std::string_view wire_name(CommandResult v) noexcept {
  switch (v) {
    case CommandResult::ok:
      return "Ok";
    case CommandResult::rejected_in_state:
      return "RejectedInState";
    case CommandResult::bad_argument:
      return "BadArgument";
    case CommandResult::unknown_opcode:
      return "UnknownOpcode";
    case CommandResult::not_authorized:
      return "NotAuthorized";
    case CommandResult::malformed:
      return "Malformed";
  }
  return {};
}

constexpr std::string_view wire_name(CalibrationState v) noexcept {
  switch (v) {
    case CalibrationState::idle:
      return "Idle";
    case CalibrationState::collecting:
      return "Collecting";
    case CalibrationState::computing:
      return "Computing";
    case CalibrationState::ready:
      return "Ready";
    case CalibrationState::failed:
      return "Failed";
    case CalibrationState::committed:
      return "Committed";
  }
  return {};
}

constexpr std::string_view wire_name(SensorState v) noexcept {
  switch (v) {
    case SensorState::ok:
      return "Ok";
    case SensorState::no_data:
      return "NoData";
    case SensorState::disconnected:
      return "Disconnected";
    case SensorState::device_alarm:
      return "DeviceAlarm";
    case SensorState::field_disturbed:
      return "FieldDisturbed";
  }
  return {};
}

constexpr std::string_view wire_name(Quality v) noexcept {
  switch (v) {
    case Quality::good:
      return "Good";
    case Quality::poor:
      return "Poor";
    case Quality::rejected:
      return "Rejected";
  }
  return {};
}

constexpr std::string_view wire_name(Reason v) noexcept {
  switch (v) {
    case Reason::none:
      return "None";
    case Reason::too_few_samples:
      return "TooFewSamples";
    case Reason::insufficient_coverage:
      return "InsufficientCoverage";
    case Reason::field_nearly_parallel_to_axis:
      return "FieldNearlyParallelToAxis";
    case Reason::not_planar:
      return "NotPlanar";
    case Reason::angles_out_of_range:
      return "AnglesOutOfRange";
    case Reason::timeout:
      return "Timeout";
    case Reason::sensor_lost:
      return "SensorLost";
    case Reason::attitude_only_sensor:
      return "AttitudeOnlySensor";
    case Reason::storage_failed:
      return "StorageFailed";
    case Reason::not_converged:
      return "NotConverged";
    case Reason::accel_disagrees:
      return "AccelDisagrees";
    case Reason::non_finite_input:
      return "NonFiniteInput";
  }
  return {};
}

constexpr std::string_view wire_name(IntegrityPage v) noexcept {
  switch (v) {
    case IntegrityPage::mount:
      return "Mount";
    case IntegrityPage::tilt:
      return "Tilt";
    case IntegrityPage::disturbance:
      return "Disturbance";
  }
  return {};
}

constexpr std::string_view wire_name(MountState v) noexcept {
  switch (v) {
    case MountState::unknown:
      return "Unknown";
    case MountState::consistent:
      return "Consistent";
    case MountState::shift_suspected:
      return "ShiftSuspected";
    case MountState::no_reference:
      return "NoReference";
  }
  return {};
}

constexpr std::string_view wire_name(BusState v) noexcept {
  switch (v) {
    case BusState::active:
      return "Active";
    case BusState::warning:
      return "Warning";
    case BusState::passive:
      return "Passive";
    case BusState::bus_off:
      return "BusOff";
    case BusState::down:
      return "Down";
  }
  return {};
}

constexpr std::string_view wire_name(HeadingReference v) noexcept {
  switch (v) {
    case HeadingReference::magnetic:
      return "Magnetic";
    case HeadingReference::true_north:
      return "True";
  }
  return {};
}

constexpr std::string_view wire_name(CalibrationFileState v) noexcept {
  switch (v) {
    case CalibrationFileState::ok:
      return "Ok";
    case CalibrationFileState::missing:
      return "Missing";
    case CalibrationFileState::other_sensor:
      return "OtherSensor";
    case CalibrationFileState::corrupt:
      return "Corrupt";
  }
  return {};
}

// The 2-bit flags (Compensated, LevelAssumed, Active): J1939's 00 = off, 01 = on, 11 = not
// available.
constexpr std::string_view flag_wire_name(std::int64_t raw) noexcept {
  if (raw == 0) return "No";
  if (raw == 1) return "Yes";
  return {};
}

// The name of raw value `raw` of an enumeration E, or "" when `raw` is not an enumerator. The
// catalog stores these as plain function pointers.
template <class E>
constexpr std::string_view enum_wire_name(std::int64_t raw) noexcept {
  if (raw < 0 || raw > 255) return {};
  return wire_name(static_cast<E>(raw));
}

}  // namespace cgw::can
