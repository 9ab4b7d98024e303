// What the calibration session (gateway/calibration/calibration_session.hpp) asks the daemon to do.
// The wiring performs each action in the order given: send a frame, run the estimator off the
// I/O thread, write or restore the durable calibration, apply a calibration to the output,
// switch the compass's output mode, change the declination.
//
// Values are wire-ready: angles in degrees, wire enums from can/protocol_enums.hpp.
#pragma once

#include <cstdint>
#include <optional>
#include <variant>
#include <vector>

#include "calib/calibration_sample.hpp"
#include "calib/estimator_options.hpp"
#include "can/protocol_enums.hpp"
#include "gateway/calibration/calibration_record.hpp"

namespace cgw::gateway {

// Send a GatewayCommandAck. opcode_raw/sequence are empty when a malformed frame did not carry
// them (sent as not-available).
struct SendAck {
  std::optional<std::uint8_t> opcode_raw;
  std::optional<std::uint8_t> sequence;
  can::CommandResult result = can::CommandResult::ok;
};

// Send a CalibrationStatus now. The session owns the schedule of this message (2 Hz while a
// calibration collects or computes, 0.2 Hz otherwise, configurable, and on every change): the
// wiring must not also send it periodically.
struct PublishStatus {
  can::CalibrationState state = can::CalibrationState::idle;
  double progress_pct = 0.0;  // [0, 100]
  double coverage_deg = 0.0;  // [0, 360]
  std::uint32_t samples = 0;
  can::Reason reason = can::Reason::none;
};

// The content of a CalibrationResult frame.
struct ResultReport {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double sigma_alpha_deg = 0.0;
  double sigma_beta_deg = 0.0;
  can::Quality quality = can::Quality::good;
  bool active = false;  // this calibration is the one applied to the output

  friend bool operator==(const ResultReport&, const ResultReport&) = default;
};

// Send a CalibrationResult: the pending result (Ready, or Failed with a rejected result), else
// the active calibration; empty when there is neither (all signals not-available).
struct PublishResult {
  std::optional<ResultReport> report;
};

// Run calib::estimate(samples, options) off the I/O thread, then feed back
// ComputeDone{session_id, result}. A ComputeDone of an older session is ignored.
struct StartCompute {
  std::uint32_t session_id = 0;
  std::vector<calib::CalibrationSample> samples;  // field in microtesla, sensor frame
  calib::EstimatorOptions options;
};

// Write `record` durably (CalibrationStore::commit with the system time), then feed back
// CommitDone. Do not apply it yet: ApplyCalibration follows on success.
struct WriteCalibration {
  CalibrationRecord record;
};

// Use `record` for the output from the next sample on (no restart).
struct ApplyCalibration {
  CalibrationRecord record;
};

// Restore the previous calibration durably (CalibrationStore::revert), then feed back
// RevertDone.
struct RestorePrevious {};

// HMR3300 in heading mode: switch it to magnetometer mode (*M) for the session, and back to
// heading mode (*H) when the collection ends.
enum class SensorMode : std::uint8_t { field, attitude };
struct SwitchSensorMode {
  SensorMode to = SensorMode::field;
};

// Use this declination (degrees, east positive) for true heading from now on (not persisted).
struct ApplyDeclination {
  double declination_deg = 0.0;
};

using SessionAction =
    std::variant<SendAck, PublishStatus, PublishResult, StartCompute, WriteCalibration,
                 ApplyCalibration, RestorePrevious, SwitchSensorMode, ApplyDeclination>;

using SessionActions = std::vector<SessionAction>;

}  // namespace cgw::gateway
