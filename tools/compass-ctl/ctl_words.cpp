#include "tools/compass-ctl/ctl_words.hpp"

#include <cmath>
#include <string_view>

#include "calib/mount_monitor.hpp"
#include "can/j1939/gateway_dtcs.hpp"
#include "can/number_text.hpp"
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

// Why the gateway refuses AdoptMonitorEstimate, from the state it is in (the session's rule:
// a calibration applied, no session running, no result Ready, and a verdict of the monitor).
std::string adopt_refusal(std::optional<CalibrationState> state) {
  const std::string no_verdict =
      "the mount monitor has no verdict yet (not enough turning since the last calibration, or "
      "a calibration without a swing to compare with)";
  if (!state) return no_verdict + ", or no calibration is applied, or a session is running";
  switch (*state) {
    case CalibrationState::idle:
      return "no calibration is applied, so the mount monitor has nothing to check";
    case CalibrationState::collecting:
    case CalibrationState::computing:
      return "a calibration session is running (abort it first)";
    case CalibrationState::ready:
      return "a calibration result is ready (commit it, or abort to discard it, first)";
    case CalibrationState::failed:
    case CalibrationState::committed:
      return no_verdict;
  }
  return no_verdict;
}

std::string signed_fixed(double v, int decimals) {
  return (v >= 0.0 ? "+" : "") + can::fixed_decimal(v, decimals);
}

std::string deg(const std::optional<double>& v, int decimals = 2) {
  return v ? can::fixed_decimal(*v, decimals) + "°" : "n/a";
}

// "alpha 1.02° ± 0.11°, beta -0.48° ± 0.09°"
template <class Page>
std::string estimate_text(const Page& p) {
  return "alpha " + deg(p.alpha_deg) + " ± " + deg(p.sigma_alpha_deg) + ", beta " +
         deg(p.beta_deg) + " ± " + deg(p.sigma_beta_deg);
}

std::string turning_text(const std::optional<double>& turning_deg) {
  return turning_deg ? degrees_text(*turning_deg) + " of turning" : "turning n/a";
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
          why = adopt_refusal(state);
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
  if (!f) return true;
  switch (*f) {
    case Fault::no_calibration:
    case Fault::calibration_poor:
    // The integrity conditions: notes, as on the native bus (docs/compass-ctl.md "Health and
    // integrity").
    case Fault::mount_shift_suspected:
    case Fault::estimates_disagree:
    case Fault::field_disturbed:
      return false;
    case Fault::compass_disconnected:
    case Fault::compass_no_data:
    case Fault::compass_fault:
    case Fault::calibration_file_bad:
    case Fault::calibration_other:
    case Fault::can_tx_dropping:
      return true;
  }
  return true;
}

std::string mount_words(const can::CompassIntegrityMountMsg& m,
                        const std::optional<can::CalibrationResultMsg>& applied) {
  switch (m.state) {
    case can::MountState::no_reference:
      return "not monitored (no calibration with a swing to compare with)";
    case can::MountState::unknown: {
      // The monitor's own rule (the gateway runs it with the defaults): a verdict after this
      // many blocks of turning.
      const calib::MountMonitorSettings rule;
      const double needed_deg = static_cast<double>(rule.min_blocks) * rule.block_turning_deg;
      return "not enough turning yet (" +
             (m.window_turning_deg ? degrees_text(*m.window_turning_deg) : std::string("n/a")) +
             " of the " + degrees_text(needed_deg) + " a verdict needs)";
    }
    case can::MountState::consistent:
      return "consistent with the calibration (" + estimate_text(m) + ", " +
             turning_text(m.window_turning_deg) + ")";
    case can::MountState::shift_suspected: {
      std::string s = "SHIFT SUSPECTED: " + estimate_text(m);
      if (applied && applied->active) {
        s += " against the applied " + deg(applied->alpha_deg) + ", " + deg(applied->beta_deg);
      }
      return s + " (" + turning_text(m.window_turning_deg) +
             "); adopt the estimate with `compass-ctl adopt`";
    }
  }
  return "mount state " + std::to_string(static_cast<int>(m.state)) + " (unknown to this version)";
}

std::string tilt_words(const can::CompassIntegrityTiltMsg& t,
                       const std::optional<can::CompassIntegrityMountMsg>& mount) {
  if (mount && mount->state == can::MountState::no_reference) return mount_words(*mount);
  const bool magnetic_known = mount && mount->alpha_deg && mount->beta_deg;
  if (!t.alpha_deg || !t.beta_deg) {
    return "no estimate (the device reports no tilt, or not enough turning yet)";
  }
  std::string s = estimate_text(t) + " from the mean tilt over driving";
  if (t.estimates_disagree) {
    s += "; DISAGREES with the magnetic estimate by more than " +
         can::fixed_decimal(calib::MountMonitorSettings{}.disagreement_sigmas, 0) +
         "σ: the accelerometer and the magnetometer are not aligned with each other, or one of "
         "them moved";
  } else if (magnetic_known) {
    s += "; agrees with the magnetic estimate";
  }
  return s;
}

std::string field_words(const can::CompassIntegrityDisturbanceMsg& d) {
  const std::string count = d.disturbances
                                ? std::to_string(*d.disturbances) +
                                      (*d.disturbances == 1 ? " disturbance" : " disturbances") +
                                      " since start"
                                : std::string("disturbances n/a");
  const std::string sigma =
      d.heading_sigma_deg ? "heading ± " + deg(d.heading_sigma_deg) + " (1σ)" : std::string();
  if (d.disturbed) {
    return "DISTURBED (magnitude " +
           (d.magnitude_deviation_uT ? signed_fixed(*d.magnitude_deviation_uT, 1) + " µT"
                                     : std::string("n/a")) +
           ", inclination " +
           (d.inclination_deviation_deg ? signed_fixed(*d.inclination_deviation_deg, 1) + "°"
                                        : std::string("n/a")) +
           "), the heading is the measured one, degraded" + (sigma.empty() ? "" : ", " + sigma) +
           ", " + count;
  }
  if (!d.heading_sigma_deg) {
    return "not checked (no calibration with a swing, or no field sample yet), " + count;
  }
  return "as calibrated, " + sigma + ", " + count;
}

}  // namespace cgw::ctl
