// The integrity report (gateway/pipeline/integrity_monitor.hpp) as the native CompassIntegrity
// pages (can/messages.hpp) carry it, in degrees: what the native and J1939 profiles send, and
// the conditions J1939 reports as DTCs. Without a reference (no calibration with a swing) the
// mount state is NoReference and every estimate not available; the disturbance count is kept.
// Pure.
#pragma once

#include "can/messages.hpp"
#include "gateway/pipeline/integrity_monitor.hpp"

namespace cgw::gateway {

struct IntegrityMessages {
  can::CompassIntegrityMountMsg mount;
  can::CompassIntegrityTiltMsg tilt;
  can::CompassIntegrityDisturbanceMsg disturbance;
};

IntegrityMessages integrity_messages(const IntegrityReport& report) noexcept;

can::MountState wire_mount_state(const IntegrityReport& report) noexcept;

// The conditions worth an operator's attention (J1939 DTCs, compass-ctl status).
struct IntegrityConditions {
  bool mount_shift_suspected = false;
  bool estimates_disagree = false;
  bool field_disturbed = false;
};
IntegrityConditions integrity_conditions(const IntegrityReport& report) noexcept;

}  // namespace cgw::gateway
