#include "gateway/profiles/native_profile.hpp"

#include <algorithm>
#include <string>

#include "can/message_catalog.hpp"
#include "can/messages.hpp"
#include "gateway/profiles/profile_support.hpp"

namespace cgw::gateway::profiles {

namespace {

// The catalog's cycle time of `kind`.
Clock::duration catalog_period(can::MessageKind kind) noexcept {
  return std::chrono::milliseconds(can::message_spec(kind).cycle_time_ms);
}

// The data messages: sent on sample or on the schedule (tx_mode), at most at their rate.
std::vector<DataTxEntry<can::MessageKind>> data_table(const GatewayConfig& c) {
  const RateSettings& r = c.rates;
  using K = can::MessageKind;
  return {
      {K::compass_heading, period_of(r.compass_heading_hz), catalog_period(K::compass_heading)},
      {K::compass_field, period_of(r.compass_field_hz), catalog_period(K::compass_field)},
      {K::compass_field_raw, period_of(r.compass_field_raw_hz),
       catalog_period(K::compass_field_raw), c.output.raw_field},
  };
}

std::vector<TxPeriod> tx_table(const GatewayConfig& c) {
  const RateSettings& r = c.rates;
  return {
      {can::MessageKind::gateway_health, period_of(r.gateway_health_hz), true},
      // Cumulative counters at their catalog cycle (1 s) whatever [rates] says: the 16-bit drop
      // counts are differenced modulo 2^16, exact only for frames a few seconds apart.
      {can::MessageKind::gateway_counters, catalog_period(can::MessageKind::gateway_counters),
       true},
      {can::MessageKind::gateway_drops, catalog_period(can::MessageKind::gateway_drops), true},
      {can::MessageKind::compass_integrity, catalog_period(can::MessageKind::compass_integrity),
       true},
  };
}

}  // namespace

can::GatewayCommandAckMsg ack_message(const SendAck& a) noexcept {
  can::GatewayCommandAckMsg m;
  if (a.opcode_raw) m.opcode = static_cast<can::Opcode>(*a.opcode_raw);
  m.sequence = a.sequence;
  m.result = a.result;
  return m;
}

can::CalibrationStatusMsg status_message(const PublishStatus& a) noexcept {
  can::CalibrationStatusMsg m;
  m.state = a.state;
  m.progress_pct = a.progress_pct;
  m.coverage_deg = a.coverage_deg;
  m.samples = a.samples;
  m.reason = a.reason;
  return m;
}

can::CalibrationResultMsg result_message(const PublishResult& a) noexcept {
  can::CalibrationResultMsg m;
  if (a.report) {
    m.alpha_deg = a.report->alpha_deg;
    m.beta_deg = a.report->beta_deg;
    m.sigma_alpha_deg = a.report->sigma_alpha_deg;
    m.sigma_beta_deg = a.report->sigma_beta_deg;
    m.quality = a.report->quality;
    m.active = a.report->active;
  }
  return m;
}

// The conversions to the narrower unsigned types are the wrap the messages promise.
can::GatewayCountersMsg counters_message(const GatewaySnapshot& g) noexcept {
  return {.serial_lines_accepted = static_cast<std::uint32_t>(g.serial_lines_accepted),
          .serial_lines_rejected = static_cast<std::uint32_t>(g.serial_lines_rejected)};
}

can::GatewayDropsMsg drops_message(const GatewaySnapshot& g) noexcept {
  return {.can_rx_dropped_kernel = static_cast<std::uint16_t>(g.can_rx_dropped_kernel),
          .commands_dropped_budget = static_cast<std::uint16_t>(g.commands_dropped_budget),
          .can_frames_dropped = static_cast<std::uint16_t>(g.can_frames_dropped),
          .commands_rejected = static_cast<std::uint16_t>(g.commands_rejected)};
}

SessionEvent session_event(const can::CommandDecode& d) noexcept {
  if (d.malformed()) {
    MalformedCommand m;
    if (d.command.opcode) m.opcode_raw = static_cast<std::uint8_t>(*d.command.opcode);
    m.sequence = d.command.sequence;
    return m;
  }
  Command c;
  c.opcode = d.command.opcode.value_or(static_cast<can::Opcode>(255));
  c.sequence = d.command.sequence.value_or(0);
  c.argument = d.command.argument.value_or(0);
  return c;
}

NativeProfile::NativeProfile(const GatewayConfig& config, Clock::time_point start)
    : ids_(id_scheme(config.can)),
      tx_(tx_table(config), start),
      data_(tx_mode_of(config), data_table(config), start),
      outputs_(config.output.heading_reference),
      disturbance_cycle_(std::chrono::milliseconds(
          can::message_spec(can::MessageKind::compass_integrity).fast_cycle_time_ms)) {}

std::vector<can_filter> NativeProfile::receive_filters() const {
  return can::gateway_receive_filters(ids_);
}

void NativeProfile::start(Clock::time_point, ProfileOutput&) {}

void NativeProfile::on_frame(const can::ReceivedFrame& f, Clock::time_point, ProfileOutput& out) {
  const can::CommandDecode d = can::decode_gateway_command(f.frame, ids_);
  if (!d.is_command()) return;
  if (d.sender) reply_to_ = *d.sender;
  out.session_events.push_back(session_event(d));
}

// Any frame on our command ID (remote and wrong-length ones included: on_frame answers them
// Malformed), told by its identifier alone.
std::optional<std::uint16_t> NativeProfile::answer_source(
    const can::ReceivedFrame& f) const noexcept {
  if ((f.frame.can_id & CAN_ERR_FLAG) != 0) return std::nullopt;
  const auto id = can::identify(f.frame.can_id & ~CAN_RTR_FLAG, ids_);
  if (!id || id->kind != can::MessageKind::gateway_command || id->node_id != ids_.node_id) {
    return std::nullopt;
  }
  if (id->peer) return *id->peer;
  return kUnaddressedSource;
}

void NativeProfile::send_data(can::MessageKind k, can::SensorState state, ProfileOutput& out) {
  switch (k) {
    case can::MessageKind::compass_heading:
      out.send(can::encode(outputs_.heading(state), ids_), can::TxClass::periodic);
      break;
    case can::MessageKind::compass_field:
      out.send(can::encode(outputs_.field(), ids_), can::TxClass::periodic);
      break;
    case can::MessageKind::compass_field_raw:
      out.send(can::encode(outputs_.field_raw(), ids_), can::TxClass::periodic);
      break;
    default:
      break;
  }
}

void NativeProfile::on_sample(const CarrierOutputs& o, Clock::time_point now, ProfileOutput& out) {
  if (data_.mode() != TxMode::on_sample) return;
  outputs_.update(o);
  // A sample was just processed: the sensor is live, whatever the link machine last said.
  const can::SensorState state =
      o.device_alarm ? can::SensorState::device_alarm : can::SensorState::ok;
  data_.on_sample(now, [&](can::MessageKind k) { send_data(k, state, out); });
}

void NativeProfile::on_tick(const GatewaySnapshot& g, Clock::time_point now, ProfileOutput& out) {
  if (g.latest && *g.latest) outputs_.update(**g.latest);
  data_.on_tick(now, [&](can::MessageKind k) { send_data(k, g.sensor_state, out); });
  tx_.for_each_due(now, [&](can::MessageKind k) {
    switch (k) {
      case can::MessageKind::gateway_health:
        send_health(g, out);
        break;
      case can::MessageKind::gateway_counters:
        out.send(can::encode(counters_message(g), ids_), can::TxClass::periodic);
        break;
      case can::MessageKind::gateway_drops:
        out.send(can::encode(drops_message(g), ids_), can::TxClass::periodic);
        break;
      case can::MessageKind::compass_integrity:
        if (g.integrity) send_integrity(*g.integrity, IntegrityPages{}, now, out);
        break;
      default:
        break;
    }
  });
  if (g.integrity && disturbance_cycle_.due(*g.integrity, now)) {
    send_integrity(*g.integrity, IntegrityPages::disturbance_only(), now, out);
  }
}

void NativeProfile::on_integrity(const IntegrityReport& r, const IntegrityChanges& c,
                                 Clock::time_point now, ProfileOutput& out) {
  send_integrity(r, IntegrityPages::changed(c), now, out);
}

void NativeProfile::send_integrity(const IntegrityReport& r, IntegrityPages pages,
                                   Clock::time_point now, ProfileOutput& out) {
  const IntegrityMessages m = integrity_messages(r);
  constexpr auto cls = can::TxClass::periodic_paged;
  if (pages.mount) out.send(can::encode(m.mount, ids_), cls);
  if (pages.tilt) out.send(can::encode(m.tilt, ids_), cls);
  if (pages.disturbance) out.send(can::encode(m.disturbance, ids_), cls);
  disturbance_cycle_.sent(r, pages, now);
}

Clock::time_point NativeProfile::next_wakeup() const noexcept {
  const Clock::time_point next = std::min(tx_.next_deadline(), data_.next_wakeup());
  const auto fast = disturbance_cycle_.next_wakeup();
  return fast ? std::min(next, *fast) : next;
}

void NativeProfile::send_health(const GatewaySnapshot& g, ProfileOutput& out) {
  out.send(can::encode(health_.next(g), ids_), can::TxClass::periodic);
}

void NativeProfile::on_ack(const SendAck& a, ProfileOutput& out) {
  out.send(can::encode(ack_message(a), ids_, reply_to_), can::TxClass::must_deliver);
}

void NativeProfile::on_status(const PublishStatus& s, ProfileOutput& out) {
  out.send(can::encode(status_message(s), ids_), can::TxClass::periodic);
}

void NativeProfile::on_result(const PublishResult& r, ProfileOutput& out) {
  out.send(can::encode(result_message(r), ids_), can::TxClass::must_deliver);
}

std::string NativeProfile::describe() const {
  return "native protocol, node " + std::to_string(ids_.node_id) + " (" +
         (ids_.extended ? "29-bit" : "11-bit") + " IDs)";
}

}  // namespace cgw::gateway::profiles
