// The gateway's integrity stage: runs the mount monitor (calib/mount_monitor.hpp) and the field
// disturbance detector (calib/field_disturbance.hpp) on every field sample, against the
// committed calibration and the field geometry of its swing (gateway/calibration/
// calibration_record.hpp, integrity_reference()). Without such a reference (no calibration, or
// one from a file written before the monitors) it reports nothing known. Pure: samples in, the
// report and what changed out; time is the sample's arrival (steady clock).
//
// Frames and units: the sensor-frame field in microtesla, as the compass measures it; the
// report's angles in radians (calib's) except where named _deg.
#pragma once

#include <cstdint>
#include <optional>

#include "calib/calibration_reference.hpp"
#include "calib/field_disturbance.hpp"
#include "calib/mount_monitor.hpp"
#include "gateway/calibration/calibration_record.hpp"
#include "gateway/serial/compass_sample.hpp"

namespace cgw::gateway {

struct IntegrityReport {
  bool reference_known = false;  // false: nothing below is meaningful
  std::uint64_t samples = 0;     // field samples seen against this reference
  calib::MountMonitorStatus mount;
  calib::FieldDisturbanceStatus disturbance;
};

// What one sample changed, for the log and for publishing on change.
struct IntegrityChanges {
  bool mount_state = false;      // Unknown / Consistent / ShiftSuspected changed
  bool disagreement = false;     // the magnetic and the tilt estimate began or ceased to disagree
  bool disturbance = false;      // the disturbance flag was raised or cleared
  bool block_completed = false;  // the monitor's estimate moved (a block of turning completed)
  bool any() const noexcept { return mount_state || disagreement || disturbance; }
};

class IntegrityMonitor {
 public:
  IntegrityMonitor(calib::MountMonitorSettings mount = {},
                   calib::FieldDisturbanceSettings disturbance = {}) noexcept;

  // A new committed calibration (or none): the monitor starts again; the disturbance count is
  // kept (it counts events since start-up).
  void set_reference(const std::optional<calib::CalibrationReference>& reference) noexcept;

  IntegrityChanges on_sample(const serial::CompassSample& s) noexcept;

  const IntegrityReport& report() const noexcept { return report_; }
  const std::optional<calib::CalibrationReference>& reference() const noexcept {
    return reference_;
  }

 private:
  calib::MountMonitorSettings mount_settings_;
  calib::FieldDisturbanceSettings disturbance_settings_;
  std::optional<calib::CalibrationReference> reference_;
  std::optional<calib::MountMonitor> mount_;
  std::optional<calib::FieldDisturbanceDetector> disturbance_;
  IntegrityReport report_;
};

// What AdoptMonitorEstimate would commit: the monitor's magnetic estimate once it has a verdict
// (Consistent or ShiftSuspected); nullopt while Unknown or without a reference.
std::optional<MonitorCandidate> monitor_candidate(const IntegrityReport& report) noexcept;

}  // namespace cgw::gateway
