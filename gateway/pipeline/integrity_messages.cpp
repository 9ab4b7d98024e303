#include "gateway/pipeline/integrity_messages.hpp"

#include <optional>

namespace cgw::gateway {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

// Fills the four angles of a page from an estimate, when there is one.
template <class Msg>
void set_estimate(Msg& m, const std::optional<calib::MountEstimate>& e) noexcept {
  if (!e) return;
  m.alpha_deg = e->misalignment.alpha_rad * kDegPerRad;
  m.beta_deg = e->misalignment.beta_rad * kDegPerRad;
  m.sigma_alpha_deg = e->sigma_alpha_rad * kDegPerRad;
  m.sigma_beta_deg = e->sigma_beta_rad * kDegPerRad;
}

}  // namespace

can::MountState wire_mount_state(const IntegrityReport& report) noexcept {
  if (!report.reference_known) return can::MountState::no_reference;
  switch (report.mount.state) {
    case calib::MountState::unknown:
      return can::MountState::unknown;
    case calib::MountState::consistent:
      return can::MountState::consistent;
    case calib::MountState::shift_suspected:
      return can::MountState::shift_suspected;
  }
  return can::MountState::unknown;
}

IntegrityMessages integrity_messages(const IntegrityReport& report) noexcept {
  IntegrityMessages out;
  out.mount.state = wire_mount_state(report);
  out.disturbance.disturbances = report.disturbance.disturbances;
  if (!report.reference_known) return out;

  const calib::MountMonitorStatus& m = report.mount;
  set_estimate(out.mount, m.magnetic);
  out.mount.window_turning_deg = m.window_turning_deg;
  set_estimate(out.tilt, m.tilt);
  out.tilt.estimates_disagree = m.estimates_disagree;

  const calib::FieldDisturbanceStatus& d = report.disturbance;
  out.disturbance.disturbed = d.disturbed;
  // Before the first sample against this reference the deviations are not known yet.
  if (report.samples > 0) {
    out.disturbance.magnitude_deviation_uT = d.magnitude_deviation;
    out.disturbance.inclination_deviation_deg = d.inclination_deviation_deg;
    out.disturbance.heading_sigma_deg = d.heading_sigma_deg;
  }
  return out;
}

IntegrityConditions integrity_conditions(const IntegrityReport& report) noexcept {
  if (!report.reference_known) return {};
  return {.mount_shift_suspected = report.mount.state == calib::MountState::shift_suspected,
          .estimates_disagree = report.mount.estimates_disagree,
          .field_disturbed = report.disturbance.disturbed};
}

}  // namespace cgw::gateway
