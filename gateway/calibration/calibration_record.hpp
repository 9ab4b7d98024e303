// A committed calibration as the gateway keeps it: the misalignment (alpha, beta) with its
// 1-sigma uncertainty, the verdict, the optional in-plane iron terms, the field geometry of the
// swing (what the integrity monitors compare live samples with), and the identity of the
// compass it was measured on. It is what the durable store writes (gateway/persistence/
// calibration_store.hpp), what the calibration session commits, and what the pipeline applies.
//
// Angles in radians (the file stores degrees); iron terms in microtesla, body x/y (the swing
// plane), exactly as calib::InPlaneIron defines them. Model and frames: docs/conventions.md.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "calib/calibration_reference.hpp"
#include "calib/calibration_result.hpp"
#include "calib/compensation.hpp"

namespace cgw::gateway {

using SystemTime = std::chrono::system_clock::time_point;

// The compass a calibration belongs to: the serial protocol name ("hmr3300", ...) and the
// sensor's identity (the configured sensor id, else the serial device path). A calibration made
// on another compass does not describe this mounting and is never applied.
struct SensorIdentity {
  std::string protocol;
  std::string sensor;

  friend bool operator==(const SensorIdentity&, const SensorIdentity&) = default;
};

// The local field as the compass saw it during the swing: the fitted circle's centre (SENSOR
// frame), its in-plane radius, the plane's offset along body z and the field noise, microtesla.
// The mount monitor and the field disturbance detector need it; the compensation does not.
struct SwingGeometry {
  Eigen::Vector3d circle_centre_sensor_uT = Eigen::Vector3d::Zero();
  double radius_uT = 0.0;  // > 0
  double plane_offset_uT = 0.0;
  double noise_sigma_uT = 0.0;

  bool operator==(const SwingGeometry& o) const noexcept {
    return circle_centre_sensor_uT == o.circle_centre_sensor_uT && radius_uT == o.radius_uT &&
           plane_offset_uT == o.plane_offset_uT && noise_sigma_uT == o.noise_sigma_uT;
  }
};

// Where a record's misalignment came from: a rotation calibration (a swing), or the mount
// monitor's estimate from ordinary driving, adopted with AdoptMonitorEstimate.
enum class CalibrationSource : std::uint8_t { swing, mount_monitor };
std::string_view to_string(CalibrationSource s) noexcept;  // "swing" / "mount_monitor"
std::optional<CalibrationSource> calibration_source_from_string(std::string_view s) noexcept;

// The mount monitor's estimate as the session may adopt it (calib/mount_monitor.hpp).
struct MonitorCandidate {
  calib::Misalignment misalignment;  // radians
  double sigma_alpha_rad = 0.0;
  double sigma_beta_rad = 0.0;
  std::uint64_t samples = 0;  // accepted samples behind it
  double turning_deg = 0.0;   // accepted turning in the monitor's window

  friend bool operator==(const MonitorCandidate&, const MonitorCandidate&) = default;
};

struct CalibrationRecord {
  SensorIdentity identity;
  // When it was committed (UTC, whole seconds); set by the store on write, read back on load.
  std::optional<SystemTime> committed_at;

  calib::Method method = calib::Method::plane;
  calib::Misalignment misalignment;  // radians
  double sigma_alpha_rad = 0.0;
  double sigma_beta_rad = 0.0;
  calib::Quality quality = calib::Quality::good;  // good or poor: rejected is never committed
  std::vector<calib::Reason> reasons;             // why poor; empty when good

  std::size_t samples = 0;
  double coverage_deg = 0.0;

  std::optional<calib::InPlaneIron> in_plane_iron;  // microtesla, body x/y

  // Absent in files written before the integrity monitors (they then have nothing to compare
  // with until the next calibration).
  std::optional<SwingGeometry> swing;

  CalibrationSource source = CalibrationSource::swing;  // absent in older files: a swing
};

// Member-wise equality (calib::InPlaneIron has no operator==).
bool same_in_plane_iron(const std::optional<calib::InPlaneIron>& a,
                        const std::optional<calib::InPlaneIron>& b) noexcept;
bool operator==(const CalibrationRecord& a, const CalibrationRecord& b) noexcept;

// The record a commit of `result` writes (committed_at unset: the store stamps it).
CalibrationRecord make_record(const calib::CalibrationResult& result, SensorIdentity identity);

// The record AdoptMonitorEstimate commits: the monitor's angles and sigma on the compass of
// `active`; the in-plane iron and the swing's field geometry are kept from `active` (the monitor
// fits neither), the swing circle's centre moved with the new body z (its component along body
// z is the vertical field plus hard iron, which stays along body z). Quality good; coverage the
// window's turning, at most 360.
CalibrationRecord record_from_monitor(const CalibrationRecord& active,
                                      const MonitorCandidate& estimate);

// What the integrity monitors compare with (calib/calibration_reference.hpp); nullopt when the
// record holds no usable swing geometry.
std::optional<calib::CalibrationReference> integrity_reference(
    const CalibrationRecord& record) noexcept;

// What the live compensation needs from a record.
calib::CommittedCalibration to_committed(const CalibrationRecord& record,
                                         bool iron_correction_enabled) noexcept;

}  // namespace cgw::gateway
