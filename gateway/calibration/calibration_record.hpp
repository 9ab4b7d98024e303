// A committed calibration as the gateway keeps it: the misalignment (alpha, beta) with its
// 1-sigma uncertainty, the verdict, the optional in-plane iron terms, and the identity of the
// compass it was measured on. It is what the durable store writes (gateway/persistence/
// calibration_store.hpp), what the calibration session commits, and what the pipeline applies.
//
// Angles in radians (the file stores degrees); iron terms in microtesla, body x/y (the swing
// plane), exactly as calib::InPlaneIron defines them. Model and frames: docs/conventions.md.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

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
};

// Member-wise equality (calib::InPlaneIron has no operator==).
bool same_in_plane_iron(const std::optional<calib::InPlaneIron>& a,
                        const std::optional<calib::InPlaneIron>& b) noexcept;
bool operator==(const CalibrationRecord& a, const CalibrationRecord& b) noexcept;

// The record a commit of `result` writes (committed_at unset: the store stamps it).
CalibrationRecord make_record(const calib::CalibrationResult& result, SensorIdentity identity);

// What the live compensation needs from a record.
calib::CommittedCalibration to_committed(const CalibrationRecord& record,
                                         bool iron_correction_enabled) noexcept;

}  // namespace cgw::gateway
