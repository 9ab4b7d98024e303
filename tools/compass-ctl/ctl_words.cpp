#include "tools/compass-ctl/ctl_words.hpp"

#include <cmath>
#include <string_view>

#include "can/j1939/gateway_dtcs.hpp"
#include "can/protocol_enum_names.hpp"

namespace cgw::ctl {

namespace {

using can::CalibrationState;
using can::CommandResult;
using can::Opcode;
using can::Reason;

std::string degrees_text(double deg) {
  return std::to_string(static_cast<long>(std::lround(deg))) + "°";
}

// The states a command leads to when it was taken.
bool leads_to(Opcode op, CalibrationState s) {
  switch (op) {
    case Opcode::start_calibration:
      return s == CalibrationState::collecting || s == CalibrationState::computing;
    case Opcode::finish_calibration:
      return s == CalibrationState::computing || s == CalibrationState::ready ||
             s == CalibrationState::failed;
    case Opcode::abort_calibration:
      return s == CalibrationState::idle || s == CalibrationState::committed;
    case Opcode::commit_calibration:
    case Opcode::revert_calibration:
    case Opcode::adopt_monitor_estimate:
      return s == CalibrationState::committed;
    case Opcode::request_status:
    case Opcode::set_declination:
      return false;
  }
  return false;
}

}  // namespace

std::string reason_words(Reason r, std::optional<double> coverage_deg, bool collecting) {
  switch (r) {
    case Reason::none:
      return collecting ? "collecting" : "no reason given";
    case Reason::too_few_samples:
      return collecting ? "too few samples so far — keep turning, slowly"
                        : "too few samples (fewer than 20 usable) — turn more slowly";
    case Reason::insufficient_coverage:
      if (coverage_deg) {
        return "only " + degrees_text(*coverage_deg) + " of the circle covered — " +
               (collecting ? "keep turning" : "turn a full circle, without gaps over 10°");
      }
      return collecting ? "not enough of the circle covered — keep turning"
                        : "not enough of the circle covered — turn a full circle";
    case Reason::field_nearly_parallel_to_axis:
      return "rejected: the turn axis is almost along the field — swing in a plane further "
             "from the field direction";
    case Reason::not_planar:
      return "rejected: the swing was not in one plane — turn on flat ground with the sensor "
             "fixed";
    case Reason::angles_out_of_range:
      return "rejected: the misalignment is beyond 20° — check the mounting and axis "
             "assignment";
    case Reason::timeout:
      return "the session timed out before the circle was complete — start again and turn "
             "faster";
    case Reason::sensor_lost:
      return "the sensor was lost during the swing — check the serial connection";
    case Reason::attitude_only_sensor:
      return "the sensor sends attitude only and cannot be switched to field output";
    case Reason::storage_failed:
      return "the calibration file could not be written — check the gateway's storage";
    case Reason::not_converged:
      return "the paper method did not converge — the estimate is less reliable";
    case Reason::accel_disagrees:
      return "the accelerometer disagrees with the magnetic estimate by more than 1° — the "
             "swing may not have been level";
    case Reason::non_finite_input:
      return "some samples were not finite numbers and were ignored — check the sensor";
  }
  return "reason code " + std::to_string(static_cast<int>(r)) + " (unknown to this version)";
}

std::string state_words(CalibrationState s) {
  switch (s) {
    case CalibrationState::idle:
      return "idle, no calibration applied";
    case CalibrationState::collecting:
      return "collecting samples";
    case CalibrationState::computing:
      return "computing the result";
    case CalibrationState::ready:
      return "result ready, not applied yet";
    case CalibrationState::failed:
      return "the last calibration failed";
    case CalibrationState::committed:
      return "a calibration is committed and applied";
  }
  return "state " + std::to_string(static_cast<int>(s));
}

std::string sensor_words(can::SensorState s) {
  switch (s) {
    case can::SensorState::ok:
      return "ok";
    case can::SensorState::no_data:
      return "no data (connected, no valid sample)";
    case can::SensorState::disconnected:
      return "disconnected (reconnecting)";
    case can::SensorState::device_alarm:
      return "device alarm (the compass flags its reading unusable)";
    case can::SensorState::field_disturbed:
      return "magnetic disturbance (the heading is the measured one, degraded)";
  }
  return "state " + std::to_string(static_cast<int>(s));
}

std::string bus_words(can::BusState s) {
  switch (s) {
    case can::BusState::active:
      return "error active (ok)";
    case can::BusState::warning:
      return "error warning";
    case can::BusState::passive:
      return "error passive";
    case can::BusState::bus_off:
      return "bus off";
    case can::BusState::down:
      return "interface down";
  }
  return "state " + std::to_string(static_cast<int>(s));
}

std::string calibration_file_words(can::CalibrationFileState s) {
  switch (s) {
    case can::CalibrationFileState::ok:
      return "ok";
    case can::CalibrationFileState::missing:
      return "missing (running uncompensated until a commit)";
    case can::CalibrationFileState::other_sensor:
      return "made with another sensor (ignored)";
    case can::CalibrationFileState::corrupt:
      return "corrupt (ignored)";
  }
  return "state " + std::to_string(static_cast<int>(s));
}

std::string quality_words(can::Quality q) {
  switch (q) {
    case can::Quality::good:
      return "good";
    case can::Quality::poor:
      return "poor (usable, see the reason)";
    case can::Quality::rejected:
      return "rejected (do not use)";
  }
  return "quality " + std::to_string(static_cast<int>(q));
}

std::string ack_words(Opcode op, CommandResult result, std::optional<CalibrationState> state) {
  const std::string name{can::wire_name(op)};
  switch (result) {
    case CommandResult::ok:
      return name + " accepted";
    case CommandResult::rejected_in_state: {
      std::string why;
      switch (op) {
        case Opcode::start_calibration:
          why = "a calibration is already running";
          break;
        case Opcode::finish_calibration:
          why = "no calibration is collecting";
          break;
        case Opcode::abort_calibration:
          why = "there is no session to abort";
          break;
        case Opcode::commit_calibration:
          why = "there is no good or poor result ready to commit";
          break;
        case Opcode::revert_calibration:
          why = "there is no previous calibration to go back to";
          break;
        case Opcode::adopt_monitor_estimate:
          why =
              "the mount monitor has no estimate yet (not enough turning since the last "
              "calibration), or a calibration session is running";
          break;
        case Opcode::request_status:
        case Opcode::set_declination:
          why = "the gateway is busy";
          break;
      }
      std::string text = name + " refused: " + why;
      if (state) text += " (gateway: " + state_words(*state) + ")";
      return text;
    }
    case CommandResult::bad_argument:
      return name + " refused: the argument is out of range";
    case CommandResult::unknown_opcode:
      return name + " refused: the gateway does not know this command (older version?)";
    case CommandResult::not_authorized:
      return name + " refused: wrong access key (--key)";
    case CommandResult::malformed:
      return name + " refused: the gateway saw a malformed frame";
  }
  return name + " answered with result " + std::to_string(static_cast<int>(result));
}

AckVerdict interpret_ack(Opcode op, CommandResult result, int attempts,
                         std::optional<CalibrationState> state_after) {
  if (result == CommandResult::ok) return {true, ack_words(op, result, state_after)};
  if (result == CommandResult::rejected_in_state && attempts > 1 && state_after &&
      leads_to(op, *state_after)) {
    return {true, std::string(can::wire_name(op)) +
                      " taken on an earlier attempt (its ack was lost; the retry was refused "
                      "because the gateway is now " +
                      state_words(*state_after) + ")"};
  }
  return {false, ack_words(op, result, state_after)};
}

std::string controller_state_words(can::n2k::ControllerState s) {
  switch (s) {
    case can::n2k::ControllerState::error_active:
      return "error active (normal)";
    case can::n2k::ControllerState::error_passive:
      return "error passive";
    case can::n2k::ControllerState::bus_off:
      return "bus off";
    case can::n2k::ControllerState::not_available:
      return "not available";
  }
  return "unknown";
}

std::string dtc_words(std::uint32_t spn, std::uint8_t fmi) {
  const auto f = can::j1939::fault_of(spn, fmi);
  const std::string code = "SPN " + std::to_string(spn) + " FMI " + std::to_string(fmi);
  return f ? std::string(can::j1939::fault_code(*f).text) + " (" + code + ")"
           : "DTC " + code + " (not one of the gateway's)";
}

bool dtc_is_fault(std::uint32_t spn, std::uint8_t fmi) {
  using can::j1939::Fault;
  const auto f = can::j1939::fault_of(spn, fmi);
  return !f || (*f != Fault::no_calibration && *f != Fault::calibration_poor);
}

}  // namespace cgw::ctl
