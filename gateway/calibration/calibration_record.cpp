#include "gateway/calibration/calibration_record.hpp"

#include <algorithm>
#include <utility>

#include "calib/misalignment.hpp"

namespace cgw::gateway {

bool same_in_plane_iron(const std::optional<calib::InPlaneIron>& oa,
                        const std::optional<calib::InPlaneIron>& ob) noexcept {
  if (oa.has_value() != ob.has_value()) return false;
  if (!oa) return true;
  const calib::InPlaneIron& a = *oa;
  const calib::InPlaneIron& b = *ob;
  return a.hard_iron_body_xy == b.hard_iron_body_xy &&
         a.soft_iron_correction == b.soft_iron_correction && a.semi_major == b.semi_major &&
         a.semi_minor == b.semi_minor && a.major_axis_angle_rad == b.major_axis_angle_rad &&
         a.residual_rms == b.residual_rms && a.refinement_iterations == b.refinement_iterations;
}

bool operator==(const CalibrationRecord& a, const CalibrationRecord& b) noexcept {
  return a.identity == b.identity && a.committed_at == b.committed_at && a.method == b.method &&
         a.misalignment == b.misalignment && a.sigma_alpha_rad == b.sigma_alpha_rad &&
         a.sigma_beta_rad == b.sigma_beta_rad && a.quality == b.quality && a.reasons == b.reasons &&
         a.samples == b.samples && a.coverage_deg == b.coverage_deg &&
         same_in_plane_iron(a.in_plane_iron, b.in_plane_iron) && a.swing == b.swing &&
         a.source == b.source;
}

CalibrationRecord make_record(const calib::CalibrationResult& result, SensorIdentity identity) {
  CalibrationRecord r;
  r.identity = std::move(identity);
  r.method = result.method;
  r.misalignment = result.misalignment;
  r.sigma_alpha_rad = result.sigma_alpha_rad;
  r.sigma_beta_rad = result.sigma_beta_rad;
  r.quality = result.quality;
  r.reasons = result.reasons;
  r.samples = result.samples;
  r.coverage_deg = result.coverage_deg;
  r.in_plane_iron = result.in_plane_iron;
  if (result.radius > 0.0) {
    r.swing = SwingGeometry{.circle_centre_sensor_uT = result.circle_centre_sensor,
                            .radius_uT = result.radius,
                            .plane_offset_uT = result.plane_offset,
                            .noise_sigma_uT = result.noise_sigma};
  }
  return r;
}

std::string_view to_string(CalibrationSource s) noexcept {
  return s == CalibrationSource::mount_monitor ? "mount_monitor" : "swing";
}

std::optional<CalibrationSource> calibration_source_from_string(std::string_view s) noexcept {
  if (s == "swing") return CalibrationSource::swing;
  if (s == "mount_monitor") return CalibrationSource::mount_monitor;
  return std::nullopt;
}

CalibrationRecord record_from_monitor(const CalibrationRecord& active,
                                      const MonitorCandidate& estimate) {
  CalibrationRecord r;
  r.identity = active.identity;
  r.method = calib::Method::plane;  // the monitor's estimator is the plane fit
  r.source = CalibrationSource::mount_monitor;
  r.misalignment = estimate.misalignment;
  r.sigma_alpha_rad = estimate.sigma_alpha_rad;
  r.sigma_beta_rad = estimate.sigma_beta_rad;
  r.quality = calib::Quality::good;
  r.samples = static_cast<std::size_t>(estimate.samples);
  r.coverage_deg = std::min(360.0, std::max(0.0, estimate.turning_deg));
  r.in_plane_iron = active.in_plane_iron;
  r.swing = active.swing;
  if (r.swing) {
    const Eigen::Vector3d n_old = calib::body_z_in_sensor(active.misalignment);
    const Eigen::Vector3d n_new = calib::body_z_in_sensor(estimate.misalignment);
    Eigen::Vector3d& c = r.swing->circle_centre_sensor_uT;
    const double along = n_old.dot(c);
    c += along * (n_new - n_old);
  }
  return r;
}

std::optional<calib::CalibrationReference> integrity_reference(
    const CalibrationRecord& record) noexcept {
  if (!record.swing || !(record.swing->radius_uT > 0.0)) return std::nullopt;
  calib::CalibrationReference ref;
  ref.misalignment = record.misalignment;
  ref.sigma_alpha_rad = record.sigma_alpha_rad;
  ref.sigma_beta_rad = record.sigma_beta_rad;
  ref.circle_centre_sensor = record.swing->circle_centre_sensor_uT;
  ref.radius = record.swing->radius_uT;
  ref.plane_offset = record.swing->plane_offset_uT;
  ref.noise_sigma = record.swing->noise_sigma_uT;
  return ref;
}

calib::CommittedCalibration to_committed(const CalibrationRecord& record,
                                         bool iron_correction_enabled) noexcept {
  calib::CommittedCalibration c;
  c.misalignment = record.misalignment;
  c.in_plane_iron = record.in_plane_iron;
  c.iron_correction_enabled = iron_correction_enabled && record.in_plane_iron.has_value();
  return c;
}

}  // namespace cgw::gateway
