#include "gateway/pipeline/integrity_monitor.hpp"

#include <chrono>
#include <cmath>

#include "gateway/pipeline/sample_tilt.hpp"

namespace cgw::gateway {

IntegrityMonitor::IntegrityMonitor(calib::MountMonitorSettings mount,
                                   calib::FieldDisturbanceSettings disturbance) noexcept
    : mount_settings_(mount), disturbance_settings_(disturbance) {}

void IntegrityMonitor::set_reference(
    const std::optional<calib::CalibrationReference>& reference) noexcept {
  reference_ = reference;
  const std::uint32_t disturbances = report_.disturbance.disturbances;
  report_ = IntegrityReport{};
  report_.disturbance.disturbances = disturbances;
  if (!reference) {
    mount_.reset();
    disturbance_.reset();
    return;
  }
  report_.reference_known = true;
  mount_.emplace(mount_settings_, *reference);
  if (disturbance_) {
    disturbance_->set_reference(*reference);  // keeps its count
  } else {
    disturbance_.emplace(disturbance_settings_, *reference);
  }
  report_.disturbance = disturbance_->status();
  report_.disturbance.disturbances = disturbances;
}

IntegrityChanges IntegrityMonitor::on_sample(const serial::CompassSample& s) noexcept {
  IntegrityChanges changes;
  if (!mount_ || !disturbance_) return changes;
  const Eigen::Vector3d* field = usable_field(s);
  if (field == nullptr) return changes;
  const calib::SensorTilt tilt = sample_tilt(s);
  const double t_s = std::chrono::duration<double>(s.arrival.time_since_epoch()).count();
  ++report_.samples;

  const calib::MountMonitorStatus before = mount_->status();
  changes.block_completed = mount_->add(t_s, *field, tilt);
  const calib::MountMonitorStatus& mount = mount_->status();
  changes.mount_state = mount.state != before.state;
  changes.disagreement = mount.estimates_disagree != before.estimates_disagree;

  // While a shift is suspected, the heading error it implies is part of the heading's sigma.
  double extra_rad = 0.0;
  if (mount.state == calib::MountState::shift_suspected && mount.magnetic) {
    const calib::Misalignment& now = mount.magnetic->misalignment;
    const calib::Misalignment& committed = reference_->misalignment;
    extra_rad = calib::heading_sigma_from_mount_rad(reference_->inclination_rad(),
                                                    std::abs(now.alpha_rad - committed.alpha_rad),
                                                    std::abs(now.beta_rad - committed.beta_rad));
  }
  const bool was_disturbed = report_.disturbance.disturbed;
  report_.disturbance = disturbance_->add(*field, tilt, extra_rad);
  changes.disturbance = report_.disturbance.disturbed != was_disturbed;
  report_.mount = mount;
  return changes;
}

std::optional<MonitorCandidate> monitor_candidate(const IntegrityReport& report) noexcept {
  const calib::MountMonitorStatus& m = report.mount;
  if (!report.reference_known || m.state == calib::MountState::unknown || !m.magnetic) {
    return std::nullopt;
  }
  return MonitorCandidate{.misalignment = m.magnetic->misalignment,
                          .sigma_alpha_rad = m.magnetic->sigma_alpha_rad,
                          .sigma_beta_rad = m.magnetic->sigma_beta_rad,
                          .samples = m.counters.accepted,
                          .turning_deg = m.window_turning_deg};
}

}  // namespace cgw::gateway
