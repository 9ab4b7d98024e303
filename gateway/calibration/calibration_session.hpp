// The rotation calibration commanded over CAN, as a pure state machine: handle(event, now)
// returns the actions to perform (gateway/calibration/calibration_session_events.hpp,
// _actions.hpp). No clocks, no I/O: `now` is the steady-clock time of the event, and everything
// slow (the estimator, the durable write) is an action whose completion comes back as an event.
//
//   Idle/Failed/Committed --Start--> Collecting --(coverage >= target and samples >= min, or
//   Finish)--> Computing --ComputeDone--> Ready (quality good/poor, not applied)
//                                       \-> Failed (rejected; Reason = the first reason)
//   Collecting --timeout--> Failed(timeout);  --sensor disconnected--> Failed(sensor_lost)
//   Ready --Commit--> (write) --CommitDone ok--> Committed (applied at once)
//   Idle/Failed/Committed --Revert--> (restore) --RevertDone ok--> Committed (previous applied)
//   Idle/Failed/Committed --AdoptMonitorEstimate (a calibration applied, the monitor has an
//     estimate)--> (write) --CommitDone ok--> Committed (the monitor's angles applied)
//   any --Abort--> Idle, nothing else changed (refused only while a write/restore runs)
//
// Every command is answered by exactly one SendAck. Checks, in this order: known opcode;
// access key (Commit, Revert, AdoptMonitorEstimate, when configured) -> NotAuthorized; argument ->
// BadArgument; state
// -> RejectedInState. A command that is not answered Ok changes nothing (state() compares equal
// before and after); the only extra output of a refusal is a one-off CalibrationStatus when the
// refusal has a Reason (a StartCalibration on an attitude-only or disconnected sensor).
//
// CalibrationStatus: the session owns its schedule. It publishes on every state change and, on
// Tick, every status_period_active while Collecting/Computing, else every status_period_idle.
// next_wakeup() says when the next Tick is needed at the latest (status due or timeout).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "calib/calibration_result.hpp"
#include "calib/calibration_sample.hpp"
#include "calib/coverage_tracker.hpp"
#include "calib/estimator_options.hpp"
#include "can/protocol_enums.hpp"
#include "gateway/calibration/calibration_record.hpp"
#include "gateway/calibration/calibration_session_actions.hpp"
#include "gateway/calibration/calibration_session_events.hpp"
#include "gateway/config/gateway_config.hpp"

namespace cgw::gateway {

using SessionClock = std::chrono::steady_clock;

struct SessionSettings {
  SensorIdentity identity;  // written into committed records
  std::chrono::seconds default_timeout{300};
  double target_coverage_deg = 360.0;
  std::uint32_t min_samples = 60;
  std::uint32_t max_samples = kMaxSessionSamples;  // reaching it finishes the collection
  std::optional<std::int32_t> access_key;
  // The sensor is an HMR3300 and the configuration allows switching *H -> *M and back.
  bool sensor_mode_switch_allowed = false;
  calib::EstimatorOptions estimator;
  SessionClock::duration status_period_active = std::chrono::milliseconds(500);
  SessionClock::duration status_period_idle = std::chrono::seconds(5);
  double declination_deg = 0.0;  // initial value (east positive)
};

// What the daemon found at start-up (CalibrationStore::load / load_previous).
struct SessionStart {
  std::optional<CalibrationRecord> active;  // the loaded calibration, applied by the daemon
  bool previous_available = false;
};

// A durable operation in flight; while one runs, only RequestStatus and SetDeclination are taken.
enum class StoreOperation : std::uint8_t { none, committing, reverting, adopting };

// Everything the session knows. Public so that tests can compare it before and after an event.
struct SessionState {
  can::CalibrationState state = can::CalibrationState::idle;
  can::Reason reason = can::Reason::none;  // why Failed / what limits Ready / storage failure
  std::uint32_t session_id = 0;            // incremented by every StartCalibration

  std::vector<calib::CalibrationSample> samples;  // while Collecting (moved to StartCompute)
  calib::CoverageStatus coverage;                 // of the current/last collection
  SessionClock::time_point deadline{};            // of the collection

  std::optional<calib::CalibrationResult> result;  // Ready, or Failed with a rejected result
  std::optional<CalibrationRecord> writing;        // the record of a commit in flight
  std::optional<CalibrationRecord> active;         // applied to the output
  bool previous_available = false;
  StoreOperation store_operation = StoreOperation::none;

  can::SensorState sensor_state = can::SensorState::ok;
  SensorOutput sensor_output = SensorOutput::unknown;
  bool sensor_mode_switched = false;  // we switched it to field mode and owe the switch back

  double declination_deg = 0.0;
  SessionClock::time_point next_status_due{};
  std::optional<MonitorCandidate> monitor;  // what AdoptMonitorEstimate would commit
};

// Full member-wise comparison (calib's types have no operator==).
bool operator==(const SessionState& a, const SessionState& b) noexcept;

class CalibrationSession {
 public:
  CalibrationSession(SessionSettings settings, SessionStart start, SessionClock::time_point now);

  SessionActions handle(const SessionEvent& event, SessionClock::time_point now);

  // The latest time at which handle(Tick{}) must run: the next CalibrationStatus or the
  // collection's timeout, whichever is first.
  SessionClock::time_point next_wakeup() const noexcept;

  const SessionState& state() const noexcept { return s_; }
  const SessionSettings& settings() const noexcept { return settings_; }

  // The CalibrationStatus / CalibrationResult content right now (also what RequestStatus sends).
  PublishStatus status() const noexcept;
  PublishResult result_report() const noexcept;

 private:
  void on(const Command& c, SessionClock::time_point now, SessionActions& out);
  void on(const MalformedCommand& c, SessionClock::time_point now, SessionActions& out);
  void on(const FieldSample& f, SessionClock::time_point now, SessionActions& out);
  void on(const ComputeDone& d, SessionClock::time_point now, SessionActions& out);
  void on(const CommitDone& d, SessionClock::time_point now, SessionActions& out);
  void on(const RevertDone& d, SessionClock::time_point now, SessionActions& out);
  void on(const SensorStateChanged& e, SessionClock::time_point now, SessionActions& out);
  void on(const SensorOutputChanged& e, SessionClock::time_point now, SessionActions& out);
  void on(const Tick& t, SessionClock::time_point now, SessionActions& out);
  void on(const MonitorEstimateChanged& e, SessionClock::time_point now, SessionActions& out);

  // The answer to a command; Ok commands perform their transition.
  can::CommandResult decide(const Command& c, SessionClock::time_point now, SessionActions& out);

  void start_collecting(std::chrono::seconds timeout, SessionClock::time_point now,
                        SessionActions& out);
  void finish_collecting(SessionClock::time_point now, SessionActions& out);
  void fail(can::Reason reason, SessionClock::time_point now, SessionActions& out);
  void end_collection(SessionActions& out);  // switch the sensor back if we switched it
  void enter(can::CalibrationState state, can::Reason reason, SessionClock::time_point now,
             SessionActions& out);
  void publish_status(SessionClock::time_point now, SessionActions& out);
  SessionClock::duration status_period() const noexcept;
  // The state with no session running: Committed while a calibration is applied, else Idle.
  can::CalibrationState resting_state() const noexcept {
    return s_.active ? can::CalibrationState::committed : can::CalibrationState::idle;
  }

  SessionSettings settings_;
  SessionState s_;
  calib::CoverageTracker tracker_;
};

// Whether a calibration is in progress (the status is on its fast schedule).
constexpr bool calibration_running(can::CalibrationState s) noexcept {
  return s == can::CalibrationState::collecting || s == can::CalibrationState::computing;
}

}  // namespace cgw::gateway
