#include "tools/compass-ctl/gateway_view.hpp"

#include "can/message_catalog.hpp"
#include "tools/compass-ctl/ctl_words.hpp"

namespace cgw::ctl {

double MessageStats::rate_hz(double now_s) const {
  std::size_t n = 0;
  std::optional<double> first;
  for (double t : recent_s) {
    if (t < now_s - kRateWindowS) continue;
    if (!first) first = t;
    ++n;
  }
  if (n < 2 || !first) return 0.0;
  const double span = now_s - *first;
  return span > 0.0 ? static_cast<double>(n - 1) / span : 0.0;
}

namespace {

template <class M>
bool take(std::optional<M>& slot, const can_frame& f, const can::IdScheme& ids) {
  auto m = can::decode<M>(f, ids);
  if (!m) return false;
  slot = *m;
  return true;
}

}  // namespace

std::optional<can::MessageKind> GatewayView::apply(const can_frame& f, const can::IdScheme& ids,
                                                   double now_s) {
  const auto id = can::identify(f.can_id, ids);
  if (!id || id->node_id != ids.node_id) return std::nullopt;
  bool ok = false;
  switch (id->kind) {
    case can::MessageKind::compass_heading:
      ok = take(heading, f, ids);
      break;
    case can::MessageKind::compass_field:
      ok = take(field, f, ids);
      break;
    case can::MessageKind::compass_field_raw:
      ok = take(field_raw, f, ids);
      break;
    case can::MessageKind::calibration_status:
      ok = take(status, f, ids);
      break;
    case can::MessageKind::calibration_result:
      ok = take(result, f, ids);
      break;
    case can::MessageKind::gateway_health:
      ok = take(health, f, ids);
      break;
    case can::MessageKind::gateway_counters:
      ok = take(counters, f, ids);
      break;
    case can::MessageKind::gateway_drops:
      ok = take(drops, f, ids);
      break;
    case can::MessageKind::compass_integrity:
      ok = take(integrity_mount, f, ids) || take(integrity_tilt, f, ids) ||
           take(integrity_disturbance, f, ids);
      break;
    case can::MessageKind::gateway_command:
    case can::MessageKind::gateway_command_ack:
      return std::nullopt;
  }
  if (!ok) return std::nullopt;
  if (id->kind == can::MessageKind::compass_heading && heading->heading_deg) {
    heading_value_s = now_s;
  }
  note(id->kind, can::message_spec(id->kind).name, now_s);
  return id->kind;
}

namespace {

void count(MessageStats& s, double now_s) {
  ++s.count;
  s.last_s = now_s;
  s.recent_s.push_back(now_s);
  while (!s.recent_s.empty() && s.recent_s.front() < now_s - kRateWindowS)
    s.recent_s.pop_front();
}

}  // namespace

void GatewayView::note(std::optional<can::MessageKind> kind, std::string_view name, double now_s) {
  if (!first_seen_s) first_seen_s = now_s;
  if (kind) count(stats[static_cast<std::size_t>(*kind)], now_s);
  auto it = by_name.find(name);
  if (it == by_name.end()) it = by_name.emplace(std::string(name), MessageStats{}).first;
  count(it->second, now_s);
}

HealthVerdict judge(const GatewayView& v) {
  HealthVerdict out;
  if (!v.health) return out;
  const auto& h = *v.health;
  if (h.sensor_state == can::SensorState::field_disturbed) {
    out.notes.push_back("sensor: " + sensor_words(h.sensor_state));
  } else if (h.sensor_state != can::SensorState::ok) {
    out.faults.push_back("sensor: " + sensor_words(h.sensor_state));
  }
  if (h.bus_state == can::BusState::passive || h.bus_state == can::BusState::bus_off ||
      h.bus_state == can::BusState::down) {
    out.faults.push_back("CAN bus: " + bus_words(h.bus_state));
  }
  if (h.calibration_file == can::CalibrationFileState::corrupt ||
      h.calibration_file == can::CalibrationFileState::other_sensor) {
    out.faults.push_back("calibration file: " + calibration_file_words(h.calibration_file));
  }
  out.health = out.faults.empty() ? Health::healthy : Health::fault;
  return out;
}

void note_integrity(const GatewayView& v, HealthVerdict& verdict) {
  if (verdict.health == Health::not_seen) return;
  // Notes, not faults: the gateway works as configured, with a heading that is less accurate
  // than the calibration promised (docs/compass-ctl.md "Health and integrity").
  if (v.integrity_mount && v.integrity_mount->state == can::MountState::shift_suspected) {
    verdict.notes.push_back(
        "mount shift suspected: the committed calibration no longer fits the driving (`compass-ctl "
        "adopt` commits the monitor's estimate)");
  }
  if (v.integrity_tilt && v.integrity_tilt->estimates_disagree) {
    verdict.notes.push_back("the magnetic and the tilt-based mount estimates disagree");
  }
  // Said once: GatewayHealth's sensor state FieldDisturbed is already a note of judge().
  if (v.integrity_disturbance && v.integrity_disturbance->disturbed &&
      !(v.health && v.health->sensor_state == can::SensorState::field_disturbed)) {
    verdict.notes.push_back("magnetic field disturbed: the heading is the measured one, degraded");
  }
}

bool integrity_settled(const GatewayView& v, double now_s) {
  if (v.integrity_mount && v.integrity_tilt && v.integrity_disturbance) return true;
  return v.first_seen_s && now_s - *v.first_seen_s >= kIntegrityWaitS;
}

}  // namespace cgw::ctl
