#include "tools/compass-ctl/view_text.hpp"

#include <algorithm>
#include <array>
#include <string_view>

#include "can/message_catalog.hpp"
#include "can/number_text.hpp"
#include "can/protocol_enum_names.hpp"

namespace cgw::ctl {

namespace {

using nlohmann::ordered_json;

std::string opt_fixed(const std::optional<double>& v, int decimals, const std::string& unit) {
  return v ? can::fixed_decimal(*v, decimals) + unit : "n/a";
}

template <class T>
ordered_json opt_json(const std::optional<T>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

std::string name(auto e) {
  return std::string(can::wire_name(e));
}

std::string result_line(const can::CalibrationResultMsg& r) {
  std::string s = "alpha " + opt_fixed(r.alpha_deg, 3, "°") + " ± " +
                  opt_fixed(r.sigma_alpha_deg, 3, "°") + ", beta " + opt_fixed(r.beta_deg, 3, "°") +
                  " ± " + opt_fixed(r.sigma_beta_deg, 3, "°") + ", quality " +
                  (r.quality ? quality_words(*r.quality) : "n/a");
  s += r.active ? ", applied" : ", not applied";
  return s;
}

ordered_json drops_json(const can::GatewayDropsMsg& d) {
  return {{"can_rx_dropped_kernel", d.can_rx_dropped_kernel},
          {"commands_dropped_budget", d.commands_dropped_budget},
          {"can_frames_dropped", d.can_frames_dropped},
          {"commands_rejected", d.commands_rejected}};
}

// The applied calibration, which a suspected shift is set beside.
std::optional<can::CalibrationResultMsg> applied(const GatewayView& v) {
  return v.result && v.result->active ? v.result : std::nullopt;
}

// The integrity lines, one per CompassIntegrity page seen, each after its label (mount, tilt,
// magnetic field).
std::string integrity_lines(const GatewayView& v, const std::array<std::string_view, 3>& labels) {
  std::string s;
  if (v.integrity_mount) {
    s += std::string(labels[0]) + mount_words(*v.integrity_mount, applied(v)) + "\n";
  }
  if (v.integrity_tilt) {
    s += std::string(labels[1]) + tilt_words(*v.integrity_tilt, v.integrity_mount) + "\n";
  }
  if (v.integrity_disturbance) {
    s += std::string(labels[2]) + field_words(*v.integrity_disturbance) + "\n";
  }
  return s;
}

// A page's estimate: alpha, beta and their sigmas (null: not available).
template <class Page>
ordered_json estimate_json(const Page& p) {
  return {{"alpha_deg", opt_json(p.alpha_deg)},
          {"beta_deg", opt_json(p.beta_deg)},
          {"sigma_alpha_deg", opt_json(p.sigma_alpha_deg)},
          {"sigma_beta_deg", opt_json(p.sigma_beta_deg)}};
}

}  // namespace

ordered_json integrity_json(const GatewayView& v) {
  if (!v.integrity_mount && !v.integrity_tilt && !v.integrity_disturbance) return nullptr;
  ordered_json j = ordered_json::object();
  if (const auto& m = v.integrity_mount) {
    ordered_json mount = {{"state", name(m->state)}};
    mount.update(estimate_json(*m));
    mount["window_turning_deg"] = opt_json(m->window_turning_deg);
    mount["words"] = mount_words(*m, applied(v));
    j["mount"] = mount;
  }
  if (const auto& t = v.integrity_tilt) {
    ordered_json tilt = estimate_json(*t);
    tilt["estimates_disagree"] = t->estimates_disagree;
    tilt["words"] = tilt_words(*t, v.integrity_mount);
    j["tilt"] = tilt;
  }
  if (const auto& d = v.integrity_disturbance) {
    j["disturbance"] = {{"disturbed", d->disturbed},
                        {"magnitude_deviation_uT", opt_json(d->magnitude_deviation_uT)},
                        {"inclination_deviation_deg", opt_json(d->inclination_deviation_deg)},
                        {"heading_sigma_deg", opt_json(d->heading_sigma_deg)},
                        {"disturbances", opt_json(d->disturbances)},
                        {"words", field_words(*d)}};
  }
  return j;
}

std::string render_result(const can::CalibrationResultMsg& r,
                          const std::optional<can::CalibrationStatusMsg>& status) {
  std::string s = "result: " + result_line(r) + "\n";
  if (status && status->reason != can::Reason::none) {
    s += "reason: " + reason_words(status->reason, status->coverage_deg, false) + "\n";
  }
  return s;
}

ordered_json result_json(const can::CalibrationResultMsg& r,
                         const std::optional<can::CalibrationStatusMsg>& status) {
  ordered_json j;
  j["event"] = "result";
  j["alpha_deg"] = opt_json(r.alpha_deg);
  j["beta_deg"] = opt_json(r.beta_deg);
  j["sigma_alpha_deg"] = opt_json(r.sigma_alpha_deg);
  j["sigma_beta_deg"] = opt_json(r.sigma_beta_deg);
  j["quality"] = r.quality ? ordered_json(name(*r.quality)) : ordered_json(nullptr);
  j["active"] = r.active;
  if (status) {
    j["state"] = name(status->state);
    j["samples"] = opt_json(status->samples);
    j["coverage_deg"] = opt_json(status->coverage_deg);
    j["reason"] = name(status->reason);
    j["reason_words"] = reason_words(status->reason, status->coverage_deg, false);
  }
  return j;
}

std::string render_status(const GatewayView& v, const HealthVerdict& verdict, double waited_s,
                          const std::string& where, std::string_view awaited) {
  std::string s;
  if (verdict.health == Health::not_seen) {
    return "gateway " + where + ": not seen (waited " + can::fixed_decimal(waited_s, 1) +
           " s for " + std::string(awaited) + ")\n";
  }
  s += "gateway " + where + ": " + (verdict.health == Health::healthy ? "healthy" : "FAULT") +
       " (seen after " + can::fixed_decimal(v.first_seen_s.value_or(0.0), 1) + " s)\n";
  for (const auto& f : verdict.faults)
    s += "  fault:            " + f + "\n";
  for (const auto& n : verdict.notes)
    s += "  note:             " + n + "\n";
  if (v.health) {
    const auto& h = *v.health;
    s += "  sensor:           " + sensor_words(h.sensor_state) + "\n";
    s += "  CAN bus:          " + bus_words(h.bus_state) + "\n";
    s += "  uptime:           " + (h.uptime_s ? std::to_string(*h.uptime_s) + " s" : "n/a") + "\n";
    s += "  calibration file: " + calibration_file_words(h.calibration_file) + "\n";
  }
  if (v.heartbeat) {
    s += "  CAN controller:   " + controller_state_words(v.heartbeat->controller1_state) +
         " (Heartbeat)\n";
  }
  if (!v.heading_flags_known) {
    s += "  heading:          " +
         (v.heading && v.heading->heading_deg
              ? opt_fixed(v.heading->heading_deg, 2, "°") + " " + name(v.heading->reference)
              : std::string("none")) +
         "\n";
  }
  if (v.status) {
    s += "  calibration:      " + state_words(v.status->state);
    if (v.status->samples) s += ", " + std::to_string(*v.status->samples) + " samples";
    s += "\n";
    if (v.status->reason != can::Reason::none) {
      s += "  reason:           " + reason_words(v.status->reason, v.status->coverage_deg, false) +
           "\n";
    }
  }
  if (v.result) s += "  active result:    " + result_line(*v.result) + "\n";
  s += integrity_lines(v, {"  mount:            ", "  tilt:             ", "  magnetic field:   "});
  if (v.drops) {
    s += "  drops (total):    kernel rx " + std::to_string(v.drops->can_rx_dropped_kernel) +
         ", commands over budget " + std::to_string(v.drops->commands_dropped_budget) +
         ", frames not sent " + std::to_string(v.drops->can_frames_dropped) +
         ", commands rejected " + std::to_string(v.drops->commands_rejected) + "\n";
  }
  if (v.counters) {
    s += "  serial lines:     " + std::to_string(v.counters->serial_lines_accepted) +
         " accepted, " + std::to_string(v.counters->serial_lines_rejected) + " rejected\n";
  }
  return s;
}

ordered_json status_json(const GatewayView& v, const HealthVerdict& verdict, double waited_s) {
  ordered_json j;
  j["event"] = "status";
  j["health"] = verdict.health == Health::healthy ? "healthy"
                : verdict.health == Health::fault ? "fault"
                                                  : "not_seen";
  j["waited_s"] = waited_s;
  j["faults"] = verdict.faults;
  j["notes"] = verdict.notes;
  if (v.health) {
    j["sensor_state"] = name(v.health->sensor_state);
    j["bus_state"] = name(v.health->bus_state);
    j["calibration_file"] = name(v.health->calibration_file);
    j["uptime_s"] = opt_json(v.health->uptime_s);
  }
  if (v.status) {
    j["calibration_state"] = name(v.status->state);
    j["samples"] = opt_json(v.status->samples);
    j["reason"] = name(v.status->reason);
  }
  if (v.heartbeat) {
    j["controller_state"] = std::string(can::n2k::lookup_name(v.heartbeat->controller1_state));
  }
  if (v.dm1) {
    ordered_json dtcs = ordered_json::array();
    for (const auto& d : v.dm1->active())
      dtcs.push_back({{"spn", d.spn}, {"fmi", d.fmi}, {"occurrences", d.occurrence_count}});
    j["dtcs"] = dtcs;
  }
  if (v.result) j["result"] = result_json(*v.result, std::nullopt);
  j["integrity"] = integrity_json(v);
  if (v.drops) j["drops"] = drops_json(*v.drops);
  return j;
}

std::string render_watch(const GatewayView& v, double now_s, const std::string& where) {
  using can::MessageKind;
  std::string s = "compass-ctl watch — gateway " + where + "\n";
  const auto rate = [&](MessageKind k) {
    return can::fixed_decimal(v.of(k).rate_hz(now_s), 1) + " Hz";
  };
  if (v.heading) {
    const auto& h = *v.heading;
    const std::string flags = v.heading_flags_known
                                  ? std::string(h.compensated ? ", compensated" : ", uncompensated")
                                  : "";
    const std::string sensor =
        v.heading_flags_known ? "   sensor " + name(h.sensor_state) : std::string();
    s += "  heading  " + opt_fixed(h.heading_deg, 2, "°") + " " + name(h.reference) + flags +
         "   pitch " + opt_fixed(h.pitch_deg, 2, "°") + "   roll " + opt_fixed(h.roll_deg, 2, "°") +
         sensor + "   [" + rate(MessageKind::compass_heading) + "]\n";
  } else {
    s += "  heading  (none yet)\n";
  }
  if (v.field) {
    s += "  field    x " + opt_fixed(v.field->x_body_uT, 2, "") + "  y " +
         opt_fixed(v.field->y_body_uT, 2, "") + "  z " + opt_fixed(v.field->z_body_uT, 2, "") +
         " µT body   [" + rate(MessageKind::compass_field) + "]\n";
  }
  if (v.field_raw) {
    s += "  raw      x " + opt_fixed(v.field_raw->x_sensor_uT, 2, "") + "  y " +
         opt_fixed(v.field_raw->y_sensor_uT, 2, "") + "  z " +
         opt_fixed(v.field_raw->z_sensor_uT, 2, "") + " µT sensor [" +
         rate(MessageKind::compass_field_raw) + "]\n";
  }
  if (v.status) {
    s += "  calib    " + state_words(v.status->state) + "   [" +
         rate(MessageKind::calibration_status) + "]\n";
  }
  if (v.health) {
    s += "  health   sensor " + name(v.health->sensor_state) + ", bus " +
         name(v.health->bus_state) + "   [" + rate(MessageKind::gateway_health) + "]\n";
  }
  s += integrity_lines(v, {"  mount    ", "  tilt     ", "  magnetic "});
  if (v.heartbeat) {
    s += "  heartbeat controller " + controller_state_words(v.heartbeat->controller1_state) + "\n";
  }
  if (v.dm1) {
    s += "  DM1      ";
    if (v.dm1->active().empty()) s += "no active DTC";
    for (std::size_t i = 0; i < v.dm1->active().size(); ++i)
      s += (i ? "; " : "") + dtc_words(v.dm1->active()[i].spn, v.dm1->active()[i].fmi);
    s += "\n";
  }
  if (v.drops) {
    s += "  drops    kernel rx " + std::to_string(v.drops->can_rx_dropped_kernel) +
         ", over budget " + std::to_string(v.drops->commands_dropped_budget) + ", not sent " +
         std::to_string(v.drops->can_frames_dropped) + ", rejected " +
         std::to_string(v.drops->commands_rejected) + "   [" + rate(MessageKind::gateway_drops) +
         "]\n";
  }
  if (v.counters) {
    s += "  serial   " + std::to_string(v.counters->serial_lines_accepted) + " lines accepted, " +
         std::to_string(v.counters->serial_lines_rejected) + " rejected   [" +
         rate(MessageKind::gateway_counters) + "]\n";
  }
  return s;
}

ordered_json watch_json(const GatewayView& v, double now_s) {
  using can::MessageKind;
  ordered_json j;
  j["event"] = "watch";
  if (v.heading) {
    j["heading_deg"] = opt_json(v.heading->heading_deg);
    j["pitch_deg"] = opt_json(v.heading->pitch_deg);
    j["roll_deg"] = opt_json(v.heading->roll_deg);
    if (v.heading_flags_known) {
      j["compensated"] = v.heading->compensated;
      j["sensor_state"] = name(v.heading->sensor_state);
    }
  }
  if (v.field) {
    j["field_body_uT"] = {opt_json(v.field->x_body_uT), opt_json(v.field->y_body_uT),
                          opt_json(v.field->z_body_uT)};
  }
  if (v.field_raw) {
    j["field_sensor_uT"] = {opt_json(v.field_raw->x_sensor_uT), opt_json(v.field_raw->y_sensor_uT),
                            opt_json(v.field_raw->z_sensor_uT)};
  }
  ordered_json rates;
  // The profile's catalog (and so its DBC's) message names: one spelling of each.
  for (const auto& [message, stats] : v.by_name)
    rates[message] = stats.rate_hz(now_s);
  j["rates_hz"] = rates;
  j["integrity"] = integrity_json(v);
  if (v.drops) j["drops"] = drops_json(*v.drops);
  return j;
}

ordered_json ack_json(can::Opcode op, std::uint8_t sequence, const CommandOutcome& outcome,
                      const AckVerdict& verdict) {
  ordered_json j;
  j["event"] = "ack";
  j["command"] = name(op);
  j["sequence"] = sequence;
  j["attempts"] = outcome.attempts;
  j["answered"] = outcome.answered;
  j["result"] = outcome.answered ? ordered_json(name(outcome.result)) : ordered_json(nullptr);
  j["success"] = verdict.success;
  j["words"] = verdict.words;
  return j;
}

ordered_json progress_json(const ProgressSnapshot& s) {
  ordered_json j;
  j["event"] = "progress";
  j["state"] = name(s.status.state);
  j["progress_pct"] = opt_json(s.status.progress_pct);
  j["coverage_deg"] = opt_json(s.status.coverage_deg);
  j["samples"] = opt_json(s.status.samples);
  j["heading_deg"] = opt_json(s.heading_deg);
  j["time_left_s"] = opt_json(s.time_left_s);
  return j;
}

}  // namespace cgw::ctl
