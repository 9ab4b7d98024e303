#include "gateway/profiles/j1939_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "can/j1939/diagnostics.hpp"
#include "can/j1939/j1939_catalog.hpp"
#include "can/j1939/native_payloads.hpp"
#include "can/j1939/standard_pgns.hpp"
#include "can/netmgmt/constants.hpp"
#include "can/netmgmt/iso_name.hpp"
#include "can/netmgmt/request_policy.hpp"
#include "gateway/profiles/native_profile.hpp"
#include "gateway/profiles/profile_support.hpp"

namespace cgw::gateway::profiles {

namespace j = can::j1939;
namespace nm = can::netmgmt;

namespace {

constexpr std::uint32_t kPgnAcknowledgement = 59392;
constexpr std::uint32_t kPgnRequest = 59904;
constexpr std::uint32_t kPgnAddressClaim = 60928;
constexpr std::uint32_t kPgnProprietaryA = 61184;
constexpr std::uint32_t kPgnCommandedAddress = 65240;

constexpr std::uint32_t u(auto pgn) {
  return static_cast<std::uint32_t>(pgn);
}

constexpr const j::J1939MessageSpec& kIntegritySpec =
    j::j1939_message_spec(j::J1939MessageKind::compass_integrity);

// A passing truck or a steel bridge disturbs the field for seconds: a warning lamp that blinks
// with the traffic would teach the driver to ignore it. That DTC is listed (and the heading
// marked FieldDisturbed, with its 1-sigma) without lighting the lamp; every other DTC lights it.
constexpr bool lights_amber(Fault f) noexcept {
  return f != Fault::field_disturbed;
}

void set(DtcTracker::Conditions& c, Fault f, bool holds) noexcept {
  c[static_cast<std::size_t>(f)] = holds;
}

// The PGNs computed from each sample (tx_mode; J1939's default is the fixed schedule). Nominal
// periods: J1939-71's 100 ms for 65256 and 61459, the native cycle times for the others.
std::vector<DataTxEntry<std::uint32_t>> data_table(const GatewayConfig& c) {
  const RateSettings& r = c.rates;
  using namespace std::chrono_literals;
  return {
      {65256, period_of(c.j1939.vds_hz), 100ms},
      {61459, period_of(c.j1939.ssi_hz), 100ms},
      {0xFF40, period_of(r.compass_heading_hz), 100ms},
      {0xFF41, period_of(r.compass_field_hz), 100ms},
      {0xFF42, period_of(r.compass_field_raw_hz), 100ms, c.output.raw_field},
  };
}

std::vector<BasicTxPeriod<std::uint32_t>> tx_table(const GatewayConfig& c) {
  const RateSettings& r = c.rates;
  return {
      {0xFF47, period_of(r.gateway_health_hz), true},
      // Cumulative counters: once a second whatever [rates] says, so that 16-bit differences of
      // consecutive frames stay exact (docs/can-protocol.md "Counters").
      {0xFF48, std::chrono::seconds(1), true},
      {0xFF49, std::chrono::seconds(1), true},
      {65226, std::chrono::seconds(1), true},  // DM1: once a second, J1939-73
      {u(kIntegritySpec.pgn), std::chrono::milliseconds(kIntegritySpec.cycle_time_ms), true},
  };
}

}  // namespace

std::uint64_t j1939_ecu_name(const J1939Settings& s, std::string_view stable_identity) noexcept {
  nm::IsoName n;
  n.identity_number = s.identity_number.value_or(nm::identity_number_from(stable_identity));
  n.manufacturer_code = s.manufacturer_code;
  n.ecu_instance = s.ecu_instance;
  n.function_instance = s.function_instance;
  n.function = s.function;
  n.vehicle_system = s.vehicle_system;
  n.vehicle_system_instance = s.vehicle_system_instance;
  n.industry_group = s.industry_group;
  n.arbitrary_address_capable = s.arbitrary_address_capable;
  return nm::pack(n);
}

J1939Profile::J1939Profile(const GatewayConfig& config, const ProfileContext& context,
                           Clock::time_point start)
    : name_(j1939_ecu_name(config.j1939, context.stable_identity)),
      stale_days_(config.j1939.calibration_stale_days),
      claimer_(nm::ClaimSettings{
          .name = name_,
          .preferred_address = context.kept_address.value_or(config.j1939.preferred_address),
          .candidates = nm::kJ1939SelfConfigurable,
          .accept_commanded_address = config.j1939.accept_commanded_address}),
      tx_(tx_table(config), start),
      data_(tx_mode_of(config), data_table(config), start),
      outputs_(config.output.heading_reference),
      disturbance_pages_(std::chrono::milliseconds(kIntegritySpec.fast_cycle_time_ms)) {}

std::vector<std::uint32_t> J1939Profile::j1939_receive_pgns() const {
  return {kPgnRequest, kPgnAddressClaim, kPgnProprietaryA, kPgnCommandedAddress,
          kPgnAcknowledgement};
}

void J1939Profile::start(Clock::time_point now, ProfileOutput& out) {
  run_claimer(nm::Start{}, now, out);
}

void J1939Profile::run_claimer(const nm::ClaimEvent& e, Clock::time_point now, ProfileOutput& out) {
  for (const nm::ClaimAction& a : claimer_.handle(e, now)) {
    if (const auto* claim = std::get_if<nm::SendAddressClaim>(&a)) {
      out.j1939_claims.push_back(claim->source_address);
    } else if (std::holds_alternative<nm::SendCannotClaim>(a)) {
      out.j1939_claims.push_back(nm::kNullAddress);
      out.log_info.push_back(
          "j1939: cannot claim an address (every candidate is held by a lower NAME); sending no "
          "data");
    } else if (const auto* changed = std::get_if<nm::AddressChanged>(&a)) {
      if (changed->address) {
        out.persist_address = *changed->address;
        out.log_info.push_back("j1939: source address " + std::to_string(*changed->address) +
                               " claimed; every PGN is sent from it, commands are taken to it");
      } else {
        out.log_info.push_back("j1939: source address lost to a lower NAME; claiming another");
      }
    }
  }
}

// Requests (to us or to all) and commands addressed to us: each would be answered.
std::optional<std::uint16_t> J1939Profile::answer_source(const j::J1939Message& m) const noexcept {
  const std::optional<std::uint8_t> own = claimer_.address();
  if (!own) return std::nullopt;
  const bool to_us = m.destination == *own;
  if ((m.pgn == kPgnRequest && (to_us || m.destination == j::kGlobalAddress)) ||
      (m.pgn == kPgnProprietaryA && to_us)) {
    return m.source;
  }
  return std::nullopt;
}

void J1939Profile::on_j1939(const j::J1939Message& m, Clock::time_point now, ProfileOutput& out) {
  const std::optional<std::uint8_t> own = claimer_.address();
  switch (m.pgn) {
    case kPgnAddressClaim:
      if (m.size == 8) {
        std::uint64_t name = 0;
        for (std::size_t i = 0; i < 8; ++i)
          name |= std::uint64_t{m.data[i]} << (8 * i);
        run_claimer(nm::ClaimReceived{m.source, name}, now, out);
      }
      return;
    case kPgnRequest:
      if (m.size >= 3) {
        const std::uint32_t pgn = std::uint32_t{m.data[0]} | (std::uint32_t{m.data[1]} << 8) |
                                  (std::uint32_t{m.data[2] & 0x03u} << 16);
        on_request(pgn, m.source, m.destination, now, out);
      }
      return;
    case kPgnCommandedAddress:
      if (m.size >= 9) {
        std::uint64_t target = 0;
        for (std::size_t i = 0; i < 8; ++i)
          target |= std::uint64_t{m.data[i]} << (8 * i);
        run_claimer(nm::CommandedAddress{target, m.data[8]}, now, out);
      }
      return;
    case kPgnProprietaryA: {
      if (!own || m.destination != *own) return;
      const can::CommandDecode d = j::decode_native_command(m.payload());
      if (!d.is_command()) return;
      reply_to_ = m.source;
      out.session_events.push_back(session_event(d));
      return;
    }
    default:
      return;
  }
}

void J1939Profile::on_request(std::uint32_t pgn, std::uint8_t requester, std::uint8_t destination,
                              Clock::time_point now, ProfileOutput& out) {
  if (pgn == kPgnAddressClaim) {
    run_claimer(nm::RequestForAddressClaim{destination}, now, out);
    return;
  }
  static constexpr std::array<std::uint32_t, 14> kRequestable{
      kPgnAddressClaim, 61459,  0xFF40, 0xFF41, 0xFF42, 0xFF45, 0xFF46,
      0xFF47,           0xFF48, 0xFF49, 0xFF4A, 65226,  65227,  65256};
  const nm::RequestDecision d =
      nm::decide_request(pgn, destination, claimer_.address(), kRequestable);
  if (std::holds_alternative<nm::Ignore>(d)) return;
  if (std::holds_alternative<nm::Nack>(d)) {
    // J1939-21 Acknowledgement: control 1 (NACK), group function 0xFF, reserved, the address
    // that asked, the PGN.
    const std::array<std::uint8_t, 8> nack{1,
                                           0xFF,
                                           0xFF,
                                           0xFF,
                                           requester,
                                           static_cast<std::uint8_t>(pgn & 0xFF),
                                           static_cast<std::uint8_t>((pgn >> 8) & 0xFF),
                                           static_cast<std::uint8_t>((pgn >> 16) & 0x03)};
    send(kPgnAcknowledgement, 6, j::kGlobalAddress, nack, out);
    return;
  }
  GatewaySnapshot empty;
  send_pgn(pgn, last_snapshot_ ? *last_snapshot_ : empty, requester, now, out);
}

void J1939Profile::on_sample(const CarrierOutputs& o, Clock::time_point now, ProfileOutput& out) {
  if (o.pitch_deg) pitch_rate_.add(*o.pitch_deg, o.sample_time);
  if (data_.mode() != TxMode::on_sample || !claimer_.may_send_data()) return;
  // A sample was just processed: the sensor is live, whatever the last tick's snapshot said.
  sample_ = o;
  outputs_.update(o);
  GatewaySnapshot g = last_snapshot_ ? *last_snapshot_ : GatewaySnapshot{};
  g.latest = &sample_;
  g.sensor_state = o.device_alarm ? can::SensorState::device_alarm : can::SensorState::ok;
  data_.on_sample(now, [&](std::uint32_t pgn) { send_pgn(pgn, g, j::kGlobalAddress, now, out); });
}

void J1939Profile::update_faults(const GatewaySnapshot& g, ProfileOutput& out) {
  DtcTracker::Conditions& c = conditions_;
  set(c, Fault::compass_disconnected, g.sensor_state == can::SensorState::disconnected);
  set(c, Fault::compass_no_data, g.sensor_state == can::SensorState::no_data);
  set(c, Fault::compass_fault, g.sensor_state == can::SensorState::device_alarm);
  set(c, Fault::calibration_file_bad, g.calibration_file == can::CalibrationFileState::corrupt);
  set(c, Fault::calibration_other, g.calibration_file == can::CalibrationFileState::other_sensor);
  const bool stale = stale_days_ > 0 && g.calibration_age &&
                     *g.calibration_age > std::chrono::hours(24) * stale_days_;
  set(c, Fault::no_calibration, !g.calibration_active || stale);
  set(c, Fault::calibration_poor, g.calibration_active && g.calibration_poor);
  // Dropping: frames were lost since the previous check (a one-second window).
  set(c, Fault::can_tx_dropping,
      dropped_seen_valid_ && g.can_frames_dropped > frames_dropped_seen_);
  frames_dropped_seen_ = g.can_frames_dropped;
  dropped_seen_valid_ = true;
  update_dtcs(g.integrity ? integrity_conditions(*g.integrity) : IntegrityConditions{}, out);
}

bool J1939Profile::update_dtcs(const IntegrityConditions& ic, ProfileOutput& out) {
  DtcTracker::Conditions& c = conditions_;
  set(c, Fault::mount_shift_suspected, ic.mount_shift_suspected);
  set(c, Fault::estimates_disagree, ic.estimates_disagree);
  set(c, Fault::field_disturbed, ic.field_disturbed);
  if (!dtcs_.update(c)) return false;
  std::string line = "j1939: active DTCs now:";
  bool any = false;
  for (std::size_t i = 0; i < kFaultCount; ++i) {
    const Fault f = static_cast<Fault>(i);
    if (!dtcs_.active(f)) continue;
    const FaultCode fc = fault_code(f);
    line += " " + std::to_string(fc.spn) + "/" + std::to_string(fc.fmi) + " (" +
            std::string(fc.text) + ")";
    any = true;
  }
  if (!any) line += " none";
  out.log_info.push_back(line);
  return true;
}

void J1939Profile::on_integrity(const IntegrityReport& r, const IntegrityChanges& c,
                                Clock::time_point now, ProfileOutput& out) {
  if (!claimer_.may_send_data()) return;  // the next periodic check after the claim has it
  send_integrity(r, IntegrityPages::changed(c), now, out);
  if (!update_dtcs(integrity_conditions(r), out)) return;
  if (change_dm1_at_ && now - *change_dm1_at_ < std::chrono::seconds(1)) return;
  change_dm1_at_ = now;
  send_dm(false, u(Pgn::dm1), j::kGlobalAddress, out);
}

void J1939Profile::send_integrity(const IntegrityReport& r, IntegrityPages pages,
                                  Clock::time_point now, ProfileOutput& out) {
  const IntegrityMessages m = integrity_messages(r);
  const std::uint32_t pgn = u(kIntegritySpec.pgn);
  const std::uint8_t prio = kIntegritySpec.priority;
  if (pages.mount) send(pgn, prio, j::kGlobalAddress, j::native_payload(m.mount), out);
  if (pages.tilt) send(pgn, prio, j::kGlobalAddress, j::native_payload(m.tilt), out);
  if (pages.disturbance) {
    send(pgn, prio, j::kGlobalAddress, j::native_payload(m.disturbance), out);
  }
  disturbance_pages_.sent(r, pages, now);
}

void J1939Profile::on_tick(const GatewaySnapshot& g, Clock::time_point now, ProfileOutput& out) {
  last_snapshot_ = g;
  run_claimer(nm::Tick{}, now, out);
  if (g.latest && *g.latest) outputs_.update(**g.latest);
  const bool may_send = claimer_.may_send_data();  // the schedule runs on; nothing leaves unclaimed
  data_.on_tick(now, [&](std::uint32_t pgn) {
    if (may_send) send_pgn(pgn, g, j::kGlobalAddress, now, out);
  });
  // The schedule's deadlines advance whether or not we may send.
  tx_.for_each_due(now, [&](std::uint32_t pgn) {
    if (may_send) send_pgn(pgn, g, j::kGlobalAddress, now, out);
  });
  if (may_send && g.integrity && disturbance_pages_.due(*g.integrity, now)) {
    send_integrity(*g.integrity, IntegrityPages::disturbance_only(), now, out);
  }
}

void J1939Profile::send(std::uint32_t pgn, std::uint8_t priority, std::uint8_t destination,
                        std::span<const std::uint8_t> payload, ProfileOutput& out) const {
  j::J1939Message m;
  m.pgn = pgn;
  m.priority = priority;
  m.destination = destination;
  m.source = claimer_.address().value_or(nm::kNullAddress);
  m.assign(payload);
  out.j1939_messages.push_back(m);
}

void J1939Profile::send_dm(bool previously_active, std::uint32_t pgn, std::uint8_t to,
                           ProfileOutput& out) {
  j::DiagnosticMessage dm;
  bool amber = false;
  for (std::size_t i = 0; i < kFaultCount; ++i) {
    const Fault f = static_cast<Fault>(i);
    const bool listed = previously_active ? dtcs_.previously_active(f) : dtcs_.active(f);
    if (!listed) continue;
    amber = amber || lights_amber(f);
    const FaultCode fc = fault_code(f);
    dm.add(j::Dtc{fc.spn, fc.fmi, dtcs_.occurrences(f)});
  }
  // DM1: the amber warning lamp while a DTC that lights it is active; DM2 reports lamps as off.
  dm.lamps.amber_warning = (!previously_active && amber) ? j::Lamp::on : j::Lamp::off;
  std::array<std::uint8_t, j::kMaxDmBytes> buf{};
  const std::size_t n = j::encode_dm(dm, buf);
  send(pgn, 6, to, std::span<const std::uint8_t>(buf.data(), n), out);
}

void J1939Profile::send_pgn(std::uint32_t pgn, const GatewaySnapshot& g, std::uint8_t to,
                            Clock::time_point now, ProfileOutput& out) {
  if (!claimer_.may_send_data()) return;
  // Values only from a sample this PGN has not carried yet: a tick without a fresh sample sends
  // not-available, never a repeat (faster input is decimated, slower input not padded).
  const auto fresh = [&](std::size_t slot) -> const CarrierOutputs* {
    if (!sensor_live(g.sensor_state) || !g.latest || !*g.latest) return nullptr;
    const CarrierOutputs& o = **g.latest;
    auto& used = last_used_[slot];
    if (used && *used >= o.key()) return nullptr;
    used = o.key();
    return &o;
  };
  switch (pgn) {
    case u(Pgn::vds): {
      j::VehicleDirectionSpeed m;
      if (const CarrierOutputs* o = fresh(0)) {
        m.compass_bearing_deg = o->heading_deg;
        m.pitch_deg = o->pitch_deg;
      }
      send(pgn, 6, j::kGlobalAddress, j::encode(m), out);
      return;
    }
    case u(Pgn::ssi): {
      j::SlopeSensorInformation m;
      const CarrierOutputs* o = fresh(1);
      if (o) {
        m.pitch_deg = o->pitch_deg;
        m.roll_deg = o->roll_deg;
        m.pitch_rate_deg_s = pitch_rate_.rate_deg_s(now);
        m.compensated = o->compensated;
        const auto age = std::chrono::duration<double, std::milli>(now - o->sample_time).count();
        m.latency_ms = age;
      }
      const auto merit = [&](bool has_value) {
        if (!has_value) return j::FigureOfMerit::not_available;
        if (g.sensor_state == can::SensorState::device_alarm) return j::FigureOfMerit::error;
        return o && o->level_assumed ? j::FigureOfMerit::degraded
                                     : j::FigureOfMerit::fully_functional;
      };
      m.pitch_fom = merit(m.pitch_deg.has_value());
      m.roll_fom = merit(m.roll_deg.has_value());
      m.pitch_rate_fom = merit(m.pitch_rate_deg_s.has_value());
      send(pgn, 3, j::kGlobalAddress, j::encode(m), out);
      return;
    }
    case u(Pgn::compass_heading):
      send(pgn, 3, j::kGlobalAddress, j::native_payload(outputs_.heading(g.sensor_state)), out);
      return;
    case u(Pgn::compass_field):
      send(pgn, 6, j::kGlobalAddress, j::native_payload(outputs_.field()), out);
      return;
    case u(Pgn::compass_field_raw):
      send(pgn, 6, j::kGlobalAddress, j::native_payload(outputs_.field_raw()), out);
      return;
    case u(Pgn::gateway_health):
      send(pgn, 6, j::kGlobalAddress, j::native_payload(health_.next(g)), out);
      return;
    case u(Pgn::gateway_counters):
      send(pgn, 6, j::kGlobalAddress, j::native_payload(counters_message(g)), out);
      return;
    case u(Pgn::gateway_drops):
      send(pgn, 6, j::kGlobalAddress, j::native_payload(drops_message(g)), out);
      return;
    case u(Pgn::dm1):
      if (to == j::kGlobalAddress) update_faults(g, out);  // the periodic one re-evaluates
      send_dm(false, pgn, j::kGlobalAddress, out);
      return;
    case u(Pgn::dm2):
      send_dm(true, pgn, to, out);
      return;
    case u(Pgn::compass_integrity): {
      // Without a report (no monitor yet) the pages say NoReference, every value not available.
      const IntegrityReport none;
      send_integrity(g.integrity ? *g.integrity : none, IntegrityPages{}, now, out);
      return;
    }
    case u(Pgn::calibration_status):
      if (last_status_) on_status(*last_status_, out);
      return;
    case u(Pgn::calibration_result):
      on_result(last_result_.value_or(PublishResult{}), out);
      return;
    default:
      return;
  }
}

Clock::time_point J1939Profile::next_wakeup() const noexcept {
  Clock::time_point t = std::min(tx_.next_deadline(), data_.next_wakeup());
  if (const auto d = disturbance_pages_.next_wakeup(); d && *d < t) t = *d;
  const auto c = claimer_.next_wakeup();
  return c && *c < t ? *c : t;
}

void J1939Profile::on_ack(const SendAck& a, ProfileOutput& out) {
  if (!claimer_.may_send_data()) return;
  send(kPgnProprietaryA, 6, reply_to_, j::native_payload(ack_message(a)), out);
}

void J1939Profile::on_status(const PublishStatus& s, ProfileOutput& out) {
  last_status_ = s;
  if (!claimer_.may_send_data()) return;
  send(u(Pgn::calibration_status), 6, j::kGlobalAddress, j::native_payload(status_message(s)), out);
}

void J1939Profile::on_result(const PublishResult& r, ProfileOutput& out) {
  last_result_ = r;
  if (!claimer_.may_send_data()) return;
  send(u(Pgn::calibration_result), 6, j::kGlobalAddress, j::native_payload(result_message(r)), out);
}

std::string J1939Profile::describe() const {
  char name[24];
  std::snprintf(name, sizeof name, "%016llX", static_cast<unsigned long long>(name_));
  return "J1939, NAME " + std::string(name) + ", claiming address " +
         std::to_string(claimer_.settings().preferred_address.value_or(0));
}

}  // namespace cgw::gateway::profiles
