// The enumerated values of the gateway's native CAN protocol, as they travel on the wire. They
// are the single source for the DBC's VAL_ tables (the message catalog reads them) and for the
// gateway's state machines, so a name or number cannot differ between code and DBC.
// (Calibration quality and reason codes originate in calib/; the gateway maps them onto the
// wire values below by name, and a test checks that mapping is complete.)
#pragma once

#include <cstdint>

namespace cgw::can {

// GatewayCommand.Opcode
enum class Opcode : std::uint8_t {
  start_calibration = 1,   // Argument: timeout in s, 0 = configured default
  finish_calibration = 2,  // Argument: unused (0)
  abort_calibration = 3,   // Argument: unused (0)
  commit_calibration = 4,  // Argument: access key when one is configured, else 0
  revert_calibration = 5,  // Argument: access key when one is configured, else 0
  request_status = 6,      // Argument: unused; answers with CalibrationStatus + CalibrationResult
  set_declination = 7,     // Argument: declination in 0.01 deg, east positive, |d| <= 180 deg
  // Argument: access key when one is configured, else 0. Commits the mount monitor's estimate
  // (docs/calibration.md "Integrity while driving") like a calibration: persisted, revertible.
  adopt_monitor_estimate = 8,
};

// GatewayCommandAck.Result
enum class CommandResult : std::uint8_t {
  ok = 0,
  rejected_in_state = 1,
  bad_argument = 2,
  unknown_opcode = 3,
  not_authorized = 4,
  malformed = 5,
};

// CalibrationStatus.State
enum class CalibrationState : std::uint8_t {
  idle = 0,
  collecting = 1,
  computing = 2,
  ready = 3,
  failed = 4,
  committed = 5,
};

// CompassHeading.SensorState and GatewayHealth.SensorState
enum class SensorState : std::uint8_t {
  ok = 0,
  no_data = 1,       // connected, but no valid sample for the configured time
  disconnected = 2,  // the serial device is gone; the reader is reconnecting
  device_alarm = 3,  // the device flags its own reading unusable
  // A valid sample whose field departs from the calibration's (magnitude or inclination): the
  // heading is the measured one but degraded; CompassIntegrity carries its 1-sigma.
  field_disturbed = 4,
};

// CalibrationResult.Quality
enum class Quality : std::uint8_t { good = 0, poor = 1, rejected = 2 };

// CalibrationStatus.Reason: the first (most important) calib reason code of a failed or poor
// calibration; names match calib's reason codes. Values are wire values: append new ones,
// never renumber (logs and service tools decode old frames with the new DBC).
enum class Reason : std::uint8_t {
  none = 0,
  too_few_samples = 1,
  insufficient_coverage = 2,
  field_nearly_parallel_to_axis = 3,
  not_planar = 4,
  angles_out_of_range = 5,
  timeout = 6,               // the session timed out before enough coverage
  sensor_lost = 7,           // the sensor disconnected during collection
  attitude_only_sensor = 8,  // sensor sends attitude only and may not be switched to field mode
  storage_failed = 9,        // the durable write of a commit failed
  not_converged = 10,        // paper method: the iteration did not converge
  accel_disagrees = 11,      // accelerometer and magnetic estimates of the tilt disagree
  non_finite_input = 12,     // some samples had NaN/inf components and were ignored
};

// CompassHeading.HeadingReference: which north the Heading signal is measured from.
enum class HeadingReference : std::uint8_t {
  magnetic = 0,
  true_north = 1,  // magnetic heading corrected by the configured declination
};

// GatewayHealth.CalibrationFile: what the gateway found in its calibration file at start-up.
enum class CalibrationFileState : std::uint8_t {
  ok = 0,
  missing = 1,       // no file: running uncompensated
  other_sensor = 2,  // made with another sensor/protocol: ignored, running uncompensated
  corrupt = 3,       // unreadable or bad checksum: ignored, running uncompensated
};

// CompassIntegrity.Page: which part of the integrity report a frame carries.
enum class IntegrityPage : std::uint8_t {
  mount = 0,        // the mount monitor's state and magnetic estimate
  tilt = 1,         // the tilt-based estimate of the mount
  disturbance = 2,  // the field disturbance detector and the heading's 1-sigma
};

// CompassIntegrity.MountState: the mount monitor's verdict on the committed calibration.
enum class MountState : std::uint8_t {
  unknown = 0,          // not enough turning since the calibration yet
  consistent = 1,       // the driving agrees with the committed alpha, beta
  shift_suspected = 2,  // the mount has moved: MountAlpha/MountBeta estimate the new one
  no_reference = 3,     // no calibration with a swing to compare with: nothing is monitored
};

// GatewayHealth.BusState
enum class BusState : std::uint8_t {
  active = 0,
  warning = 1,
  passive = 2,
  bus_off = 3,
  down = 4,  // interface administratively down (ENETDOWN)
};

}  // namespace cgw::can
