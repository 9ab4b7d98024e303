// The events the calibration session (gateway/calibration/calibration_session.hpp) reacts to. The
// daemon's wiring produces them: decoded GatewayCommand frames, compass samples, completions of
// the work the session asked for (compute, durable write, revert), sensor state changes and
// timer ticks. The time of each event is passed separately to handle() (steady clock).
//
// Fields are in the SENSOR frame and in microtesla / degrees, as gateway/serial delivers them.
#pragma once

#include <cstdint>
#include <optional>
#include <variant>

#include <Eigen/Core>

#include "calib/calibration_result.hpp"
#include "can/protocol_enums.hpp"
#include "gateway/calibration/calibration_record.hpp"
#include "gateway/serial/compass_sample.hpp"

namespace cgw::gateway {

// A GatewayCommand frame for this node, decoded. `opcode` may hold any raw value (the CAN layer
// does not judge it): an unknown one is answered UnknownOpcode.
struct Command {
  can::Opcode opcode{};
  std::uint8_t sequence = 0;
  std::int32_t argument = 0;
};

// A GatewayCommand frame for this node that could not be decoded (wrong length, remote frame,
// not-available Sequence). It is answered Malformed, echoing whatever could be read.
struct MalformedCommand {
  std::optional<std::uint8_t> opcode_raw;
  std::optional<std::uint8_t> sequence;
};

// A sample that carries the sensor-frame field (HMR3300 *M, XDR, CCD, OS5000).
struct FieldSample {
  Eigen::Vector3d field_sensor_uT = Eigen::Vector3d::Zero();
  std::optional<double> pitch_sensor_deg;
  std::optional<double> roll_sensor_deg;
  std::optional<Eigen::Vector3d> accel_sensor_g;
};

// The result of the StartCompute with the same session_id.
struct ComputeDone {
  std::uint32_t session_id = 0;
  calib::CalibrationResult result;
};

// The WriteCalibration finished. `previous_available`: a valid <file>.prev exists now
// (CommitOutcome::previous_available).
struct CommitDone {
  bool ok = false;
  bool previous_available = false;
};

// The RestorePrevious finished: `restored` is the calibration now current, empty when the store
// refused or failed (RevertOutcome).
struct RevertDone {
  std::optional<CalibrationRecord> restored;
  bool previous_available = false;
};

struct SensorStateChanged {
  can::SensorState state = can::SensorState::ok;
};

// What the compass delivers: the field (calibration possible), or only its own attitude
// (HMR3300 *H, HPR, HDG). Sent by the wiring when it changes; unknown until the first sample.
enum class SensorOutput : std::uint8_t { unknown, field, attitude_only };

struct SensorOutputChanged {
  SensorOutput output = SensorOutput::unknown;
};

// Time passes (a timer): timeouts and the CalibrationStatus schedule.
struct Tick {};

// The mount monitor's current estimate (gateway/pipeline/integrity_monitor.hpp), sent by the
// wiring whenever it changes; empty while the monitor has none (not enough turning yet, or no
// reference). What AdoptMonitorEstimate would commit.
struct MonitorEstimateChanged {
  std::optional<MonitorCandidate> estimate;
};

using SessionEvent =
    std::variant<Command, MalformedCommand, FieldSample, ComputeDone, CommitDone, RevertDone,
                 SensorStateChanged, SensorOutputChanged, Tick, MonitorEstimateChanged>;

// The session's view of a compass sample: a FieldSample when it carries the field.
std::optional<FieldSample> field_sample_of(const serial::CompassSample& sample) noexcept;

// What a sample says about the compass's output: field, attitude only, or nothing new (unknown).
SensorOutput output_of(const serial::CompassSample& sample) noexcept;

}  // namespace cgw::gateway
