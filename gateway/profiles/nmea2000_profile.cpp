#include "gateway/profiles/nmea2000_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "can/messages.hpp"
#include "can/netmgmt/iso_name.hpp"
#include "can/netmgmt/request_policy.hpp"
#include "can/nmea2000/n2k_id.hpp"
#include "can/nmea2000/pgn_list.hpp"
#include "can/nmea2000/product_information.hpp"
#include "can/nmea2000/proprietary.hpp"
#include "can/nmea2000/standard_pgns.hpp"
#include "gateway/profiles/native_profile.hpp"
#include "gateway/profiles/profile_support.hpp"

#ifndef CGW_VERSION
#define CGW_VERSION "unknown"
#endif

namespace cgw::gateway::profiles {

namespace n2k = can::n2k;
namespace nm = can::netmgmt;
using namespace std::chrono_literals;

namespace {

constexpr std::uint32_t kPgnCompassField = 65281;
constexpr std::uint32_t kPgnCompassFieldRaw = 65282;
constexpr std::uint32_t kPgnCalibrationStatus = 65285;
constexpr std::uint32_t kPgnCalibrationResult = 65286;
constexpr std::uint32_t kPgnCalibrationResultSigma = 65288;

// Sorted, for 126464 and the request policy.
constexpr std::array<std::uint32_t, 15> kTransmitPgns{
    n2k::kPgnIsoAcknowledgement,
    n2k::kPgnIsoAddressClaim,
    n2k::kPgnProprietaryAddressed,
    kPgnCompassField,
    kPgnCompassFieldRaw,
    kPgnCalibrationStatus,
    kPgnCalibrationResult,
    kPgnCalibrationResultSigma,
    n2k::kPgnPgnList,
    n2k::kPgnHeartbeat,
    n2k::kPgnProductInformation,
    n2k::kPgnVesselHeading,
    n2k::kPgnRateOfTurn,
    n2k::kPgnAttitude,
    n2k::kPgnMagneticVariation,
};
constexpr std::array<std::uint32_t, 4> kReceivePgns{
    n2k::kPgnIsoAcknowledgement,
    n2k::kPgnIsoRequest,
    n2k::kPgnIsoAddressClaim,
    n2k::kPgnProprietaryAddressed,
};
// PGNs a request may ask for (every one we send, but the proprietary addressed one, which only
// answers commands).
constexpr std::array<std::uint32_t, 14> kRequestable{
    n2k::kPgnIsoAddressClaim,
    kPgnCompassField,
    kPgnCompassFieldRaw,
    kPgnCalibrationStatus,
    kPgnCalibrationResult,
    kPgnCalibrationResultSigma,
    n2k::kPgnPgnList,
    n2k::kPgnHeartbeat,
    n2k::kPgnProductInformation,
    n2k::kPgnVesselHeading,
    n2k::kPgnRateOfTurn,
    n2k::kPgnAttitude,
    n2k::kPgnMagneticVariation,
    n2k::kPgnIsoAcknowledgement,
};

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

std::optional<double> rad(std::optional<double> deg) {
  if (!deg) return std::nullopt;
  return *deg * kRadPerDeg;
}

// Yaw in -pi..pi (127257) from a heading in degrees.
std::optional<double> yaw_rad(std::optional<double> heading_deg) {
  if (!heading_deg) return std::nullopt;
  return std::remainder(*heading_deg, 360.0) * kRadPerDeg;
}

std::string text_of(std::uint64_t v) {
  return std::to_string(v);
}

}  // namespace

std::uint64_t nmea2000_name(const Nmea2000Settings& s, std::string_view stable_identity) noexcept {
  nm::IsoName n;
  n.identity_number = s.unique_number.value_or(nm::identity_number_from(stable_identity));
  n.manufacturer_code = s.manufacturer_code;
  n.ecu_instance = static_cast<std::uint8_t>(s.device_instance & 0x07);
  n.function_instance = static_cast<std::uint8_t>(s.device_instance >> 3);
  n.function = s.device_function;
  n.vehicle_system = s.device_class;
  n.vehicle_system_instance = s.system_instance;
  n.industry_group = nm::industry_group::kMarine;
  n.arbitrary_address_capable = true;
  return nm::pack(n);
}

std::span<const std::uint32_t> Nmea2000Profile::transmit_pgns() noexcept {
  return kTransmitPgns;
}
std::span<const std::uint32_t> Nmea2000Profile::receive_pgns() noexcept {
  return kReceivePgns;
}

Nmea2000Profile::Nmea2000Profile(const GatewayConfig& config, const ProfileContext& context,
                                 Clock::time_point start)
    : manufacturer_code_(config.nmea2000.manufacturer_code),
      raw_field_(config.output.raw_field),
      disturbed_heading_(config.nmea2000.disturbed_heading),
      name_(nmea2000_name(config.nmea2000, context.stable_identity)),
      software_version_(std::string("compass-gateway ") + CGW_VERSION),
      serial_code_(text_of(nm::unpack(name_).identity_number)),
      claimer_(nm::ClaimSettings{
          .name = name_,
          .preferred_address = context.kept_address.value_or(config.nmea2000.preferred_address),
          .candidates = nm::kNmea2000Candidates,
          .accept_commanded_address = false}),
      tx_({{n2k::kPgnMagneticVariation, period_of(config.nmea2000.variation_hz), true},
           {n2k::kPgnHeartbeat, period_of(config.nmea2000.heartbeat_hz), true}},
          start),
      // The PGNs computed from each sample; nominal periods are NMEA 2000's (127250, 127251:
      // 100 ms; 127257: 1 s) and the native cycle time for the field.
      data_(tx_mode_of(config),
            {{n2k::kPgnVesselHeading, period_of(config.nmea2000.heading_hz), 100ms},
             {n2k::kPgnRateOfTurn, period_of(config.nmea2000.rate_of_turn_hz), 100ms},
             {n2k::kPgnAttitude, period_of(config.nmea2000.attitude_hz), 1000ms},
             {kPgnCompassField, period_of(config.nmea2000.field_hz), 100ms},
             {kPgnCompassFieldRaw, period_of(config.nmea2000.field_hz), 100ms,
              config.output.raw_field}},
            start),
      rate_of_turn_(config.nmea2000.rate_of_turn_window) {}

std::vector<can_filter> Nmea2000Profile::receive_filters() const {
  // PDU1 PGNs we consume, from any sender, any priority, to any destination (a request or a
  // claim for global, and what is addressed to us; our address changes at run time, so the
  // destination is checked in on_frame): PF 0xE8, 0xEA, 0xEE, 0xEF.
  std::vector<can_filter> f;
  for (std::uint32_t pf : {0xE8u, 0xEAu, 0xEEu, 0xEFu}) {
    f.push_back({(pf << 16) | CAN_EFF_FLAG, 0x03FF0000u | CAN_EFF_FLAG | CAN_RTR_FLAG});
  }
  // Remote frames on the command PGN are to be answered Malformed: let RTR through there.
  f.push_back({(0xEFu << 16) | CAN_EFF_FLAG | CAN_RTR_FLAG, 0x03FF0000u | CAN_EFF_FLAG});
  return f;
}

n2k::N2kRoute Nmea2000Profile::route(std::uint8_t destination) const noexcept {
  n2k::N2kRoute r;
  r.source = claimer_.address().value_or(nm::kNullAddress);
  r.destination = destination;
  return r;
}

void Nmea2000Profile::start(Clock::time_point now, ProfileOutput& out) {
  run_claimer(nm::Start{}, now, out);
}

void Nmea2000Profile::run_claimer(const nm::ClaimEvent& e, Clock::time_point now,
                                  ProfileOutput& out) {
  for (const nm::ClaimAction& a : claimer_.handle(e, now)) {
    if (const auto* claim = std::get_if<nm::SendAddressClaim>(&a)) {
      n2k::N2kRoute r;
      r.source = claim->source_address;
      out.send(n2k::encode(n2k::IsoAddressClaim{name_}, r), can::TxClass::must_deliver);
    } else if (std::holds_alternative<nm::SendCannotClaim>(a)) {
      n2k::N2kRoute r;
      r.source = nm::kNullAddress;
      out.send(n2k::encode(n2k::IsoAddressClaim{name_}, r), can::TxClass::must_deliver);
      out.log_info.push_back(
          "nmea2000: cannot claim an address (every candidate is held by a lower NAME); "
          "sending no data");
    } else if (const auto* changed = std::get_if<nm::AddressChanged>(&a)) {
      if (changed->address) {
        out.persist_address = *changed->address;
        out.log_info.push_back("nmea2000: source address " + std::to_string(*changed->address) +
                               " claimed");
      } else {
        out.log_info.push_back("nmea2000: source address lost to a lower NAME; claiming another");
      }
    }
  }
}

// Requests (to us or to all) and commands addressed to us: each would be answered.
std::optional<std::uint16_t> Nmea2000Profile::answer_source(
    const can::ReceivedFrame& rf) const noexcept {
  const canid_t c = rf.frame.can_id;
  if ((c & CAN_ERR_FLAG) != 0 || (c & CAN_EFF_FLAG) == 0) return std::nullopt;
  const auto id = n2k::parse_can_id(c & ~CAN_RTR_FLAG);
  const std::optional<std::uint8_t> own = claimer_.address();
  if (!id || !own) return std::nullopt;
  const bool to_us = id->destination == *own;
  if ((id->pgn == n2k::kPgnIsoRequest && (to_us || id->destination == n2k::kGlobalAddress)) ||
      (id->pgn == n2k::kPgnProprietaryAddressed && to_us)) {
    return id->source;
  }
  return std::nullopt;
}

void Nmea2000Profile::on_frame(const can::ReceivedFrame& rf, Clock::time_point now,
                               ProfileOutput& out) {
  const can_frame& f = rf.frame;
  if ((f.can_id & CAN_ERR_FLAG) != 0 || (f.can_id & CAN_EFF_FLAG) == 0) return;
  const auto id = n2k::parse_can_id(f.can_id & ~CAN_RTR_FLAG);
  if (!id) return;
  const std::optional<std::uint8_t> own = claimer_.address();

  switch (id->pgn) {
    case n2k::kPgnIsoAddressClaim: {
      if ((f.can_id & CAN_RTR_FLAG) != 0) return;
      if (const auto c = n2k::decode<n2k::IsoAddressClaim>(f)) {
        run_claimer(nm::ClaimReceived{c->id.source, c->message.name}, now, out);
      }
      return;
    }
    case n2k::kPgnIsoRequest: {
      if ((f.can_id & CAN_RTR_FLAG) != 0) return;
      if (const auto r = n2k::decode<n2k::IsoRequest>(f)) {
        on_request(r->message.pgn, r->id.source, r->id.destination,
                   last_snapshot_ ? &*last_snapshot_ : nullptr, now, out);
      }
      return;
    }
    case n2k::kPgnProprietaryAddressed: {
      if (!own || id->destination != *own) return;
      const n2k::N2kCommandDecode d = n2k::decode_calibration_command(f, *own, manufacturer_code_);
      if (!d.decode.is_command()) return;
      reply_to_ = d.id.source;
      out.session_events.push_back(session_event(d.decode));
      return;
    }
    default:
      return;  // 59392 and anything else: nothing we act on
  }
}

void Nmea2000Profile::on_request(std::uint32_t pgn, std::uint8_t requester,
                                 std::uint8_t destination, const GatewaySnapshot* g,
                                 Clock::time_point now, ProfileOutput& out) {
  if (pgn == n2k::kPgnIsoAddressClaim) {
    run_claimer(nm::RequestForAddressClaim{destination}, now, out);
    return;
  }
  const nm::RequestDecision d =
      nm::decide_request(pgn, destination, claimer_.address(), kRequestable);
  if (std::holds_alternative<nm::Ignore>(d)) return;
  if (std::holds_alternative<nm::Nack>(d)) {
    n2k::IsoAcknowledgement nak;
    nak.control = n2k::IsoControl::nak;
    nak.pgn = pgn;
    out.send(n2k::encode(nak, route(requester)), can::TxClass::must_deliver);
    return;
  }
  GatewaySnapshot empty;
  send_pgn(pgn, g ? *g : empty, requester, now, out);
}

std::size_t Nmea2000Profile::slot(std::uint32_t pgn) const noexcept {
  switch (pgn) {
    case n2k::kPgnVesselHeading:
      return 0;
    case n2k::kPgnRateOfTurn:
      return 1;
    case n2k::kPgnAttitude:
      return 2;
    case kPgnCompassField:
      return 3;
    case kPgnCompassFieldRaw:
      return 4;
    default:
      return 7;
  }
}

bool Nmea2000Profile::heading_withheld(const CarrierOutputs& o) const noexcept {
  return o.field_disturbed && disturbed_heading_ == DisturbedHeading::not_available;
}

const CarrierOutputs* Nmea2000Profile::take_fresh(std::uint32_t pgn,
                                                  const GatewaySnapshot& g) noexcept {
  if (!g.latest || !*g.latest) return nullptr;
  const CarrierOutputs& o = **g.latest;
  // A stale or disconnected sensor must not look live, whatever was cached.
  if (!sensor_live(g.sensor_state)) return nullptr;
  auto& used = last_used_[slot(pgn)];
  if (used && *used >= o.key()) return nullptr;
  used = o.key();
  return &o;
}

void Nmea2000Profile::on_sample(const CarrierOutputs& o, Clock::time_point now,
                                ProfileOutput& out) {
  sid_ = sid_sample_ ? static_cast<std::uint8_t>(sid_ >= 252 ? 0 : sid_ + 1) : std::uint8_t{0};
  sid_sample_ = o.key();
  const bool withheld = heading_withheld(o);
  // The rate starts again after a disturbance: the samples just before the flag was raised (it
  // takes two) may already be disturbed, and a slope across the gap would mix both.
  if (withheld && !rate_withheld_) rate_of_turn_.reset();
  rate_withheld_ = withheld;
  if (o.heading_deg && !withheld) {
    if (rate_reference_ != o.reference) rate_of_turn_.reset();
    rate_reference_ = o.reference;
    rate_of_turn_.add(*o.heading_deg, o.sample_time);
  }
  if (data_.mode() != TxMode::on_sample || !claimer_.may_send_data()) return;
  // A sample was just processed: the sensor is live, whatever the last tick's snapshot said.
  sample_ = o;
  GatewaySnapshot g = last_snapshot_ ? *last_snapshot_ : GatewaySnapshot{};
  g.latest = &sample_;
  g.sensor_state = o.device_alarm ? can::SensorState::device_alarm : can::SensorState::ok;
  data_.on_sample(now, [&](std::uint32_t pgn) { send_pgn(pgn, g, nm::kGlobalAddress, now, out); });
}

void Nmea2000Profile::on_tick(const GatewaySnapshot& g, Clock::time_point now, ProfileOutput& out) {
  last_snapshot_ = g;
  run_claimer(nm::Tick{}, now, out);
  const bool may_send = claimer_.may_send_data();  // the schedule runs on; nothing leaves unclaimed
  data_.on_tick(now, [&](std::uint32_t pgn) {
    if (may_send) send_pgn(pgn, g, nm::kGlobalAddress, now, out);
  });
  // The schedule's deadlines advance whether or not we may send.
  tx_.for_each_due(now, [&](std::uint32_t pgn) {
    if (may_send) send_pgn(pgn, g, nm::kGlobalAddress, now, out);
  });
}

void Nmea2000Profile::send_pgn(std::uint32_t pgn, const GatewaySnapshot& g, std::uint8_t to,
                               Clock::time_point now, ProfileOutput& out) {
  if (!claimer_.may_send_data()) return;
  const auto sid_for = [this](const CarrierOutputs* o) -> std::optional<std::uint8_t> {
    if (!o || !sid_sample_ || *sid_sample_ != o->key()) return std::nullopt;
    return sid_;
  };
  switch (pgn) {
    case n2k::kPgnVesselHeading: {
      n2k::VesselHeading m;
      const CarrierOutputs* o = take_fresh(pgn, g);
      m.sid = sid_for(o);
      m.variation_rad = rad(g.declination_east_deg);
      if (g.latest && *g.latest) {
        m.reference = (*g.latest)->reference == can::HeadingReference::true_north
                          ? n2k::DirectionReference::true_north
                          : n2k::DirectionReference::magnetic;
      }
      if (o && !heading_withheld(*o)) {
        m.heading_rad = rad(o->heading_deg);
        m.deviation_rad = rad(o->deviation_east_deg);
      }
      out.send(n2k::encode(m, route()), can::TxClass::periodic);
      return;
    }
    case n2k::kPgnRateOfTurn: {
      n2k::RateOfTurn m;
      const CarrierOutputs* o = take_fresh(pgn, g);
      m.sid = sid_for(o);
      if (sensor_live(g.sensor_state) && !rate_withheld_) {
        m.rate_rad_s = rad(rate_of_turn_.rate_deg_s(now));
      }
      out.send(n2k::encode(m, route()), can::TxClass::periodic);
      return;
    }
    case n2k::kPgnAttitude: {
      n2k::Attitude m;
      const CarrierOutputs* o = take_fresh(pgn, g);
      m.sid = sid_for(o);
      if (o) {
        if (!heading_withheld(*o)) m.yaw_rad = yaw_rad(o->heading_deg);
        m.pitch_rad = rad(o->pitch_deg);
        m.roll_rad = rad(o->roll_deg);
      }
      out.send(n2k::encode(m, route()), can::TxClass::periodic);
      return;
    }
    case n2k::kPgnMagneticVariation: {
      if (!g.declination_east_deg) return;  // nothing known: not sent at all
      n2k::MagneticVariation m;
      m.source = n2k::MagneticVariationSource::manual;
      m.variation_rad = rad(g.declination_east_deg);
      out.send(n2k::encode(m, route()), can::TxClass::periodic);
      return;
    }
    case kPgnCompassField: {
      can::CompassFieldMsg m;
      if (const CarrierOutputs* o = take_fresh(pgn, g); o && o->field_body_uT) {
        m.x_body_uT = o->field_body_uT->x();
        m.y_body_uT = o->field_body_uT->y();
        m.z_body_uT = o->field_body_uT->z();
      }
      out.send(n2k::encode(m, route(), manufacturer_code_), can::TxClass::periodic);
      return;
    }
    case kPgnCompassFieldRaw: {
      if (!raw_field_) return;
      can::CompassFieldRawMsg m;
      if (const CarrierOutputs* o = take_fresh(pgn, g); o && o->field_sensor_uT) {
        m.x_sensor_uT = o->field_sensor_uT->x();
        m.y_sensor_uT = o->field_sensor_uT->y();
        m.z_sensor_uT = o->field_sensor_uT->z();
      }
      out.send(n2k::encode(m, route(), manufacturer_code_), can::TxClass::periodic);
      return;
    }
    case n2k::kPgnHeartbeat: {
      n2k::Heartbeat m;
      m.interval_ms = 60000;
      m.sequence_counter = heartbeat_sequence_;
      heartbeat_sequence_ = n2k::next_heartbeat_sequence(heartbeat_sequence_);
      m.controller1_state =
          g.bus_state == can::BusState::passive   ? n2k::ControllerState::error_passive
          : g.bus_state == can::BusState::bus_off ? n2k::ControllerState::bus_off
                                                  : n2k::ControllerState::error_active;
      out.send(n2k::encode(m, route()), can::TxClass::periodic);
      return;
    }
    case n2k::kPgnProductInformation: {
      n2k::ProductInformation m;
      m.product_code = 0;
      m.model_id = n2k::ProductText(std::string_view("compass-gateway"));
      m.software_version = n2k::ProductText(std::string_view(software_version_));
      m.model_version = n2k::ProductText(std::string_view("NMEA 2000 profile"));
      m.model_serial_code = n2k::ProductText(std::string_view(serial_code_));
      m.certification_level = 1;  // Level B; not certified: the field has no "none" (docs)
      m.load_equivalency = 1;
      // Named: a range-for over .view() of the temporary would outlive the frames.
      const n2k::FastPacketFrames frames = n2k::encode(m, route(), fast_packets_);
      for (const can_frame& f : frames.view())
        out.send(f, can::TxClass::must_deliver);  // frames of one packet share an ID
      return;
    }
    case n2k::kPgnPgnList: {
      // A request is answered with both lists, to the requester (126464 is addressed).
      for (auto function : {n2k::PgnListFunction::transmit, n2k::PgnListFunction::receive}) {
        const n2k::PgnList m =
            n2k::make_pgn_list(function, function == n2k::PgnListFunction::transmit
                                             ? std::span<const std::uint32_t>(kTransmitPgns)
                                             : std::span<const std::uint32_t>(kReceivePgns));
        const n2k::FastPacketFrames frames = n2k::encode(m, route(to), fast_packets_);
        for (const can_frame& f : frames.view())
          out.send(f, can::TxClass::must_deliver);
      }
      return;
    }
    case kPgnCalibrationStatus:
      if (last_status_) on_status(*last_status_, out);
      return;
    case kPgnCalibrationResult:
    case kPgnCalibrationResultSigma:
      on_result(last_result_.value_or(PublishResult{}), out);
      return;
    default:
      return;
  }
}

Clock::time_point Nmea2000Profile::next_wakeup() const noexcept {
  const Clock::time_point t = std::min(tx_.next_deadline(), data_.next_wakeup());
  const auto c = claimer_.next_wakeup();
  return c && *c < t ? *c : t;
}

void Nmea2000Profile::on_ack(const SendAck& a, ProfileOutput& out) {
  if (!claimer_.may_send_data()) return;
  out.send(n2k::encode(ack_message(a), route(reply_to_), manufacturer_code_),
           can::TxClass::must_deliver);
}

void Nmea2000Profile::on_status(const PublishStatus& s, ProfileOutput& out) {
  last_status_ = s;
  if (!claimer_.may_send_data()) return;
  out.send(n2k::encode(status_message(s), route(), manufacturer_code_), can::TxClass::periodic);
}

void Nmea2000Profile::on_result(const PublishResult& r, ProfileOutput& out) {
  last_result_ = r;
  if (!claimer_.may_send_data()) return;
  for (const can_frame& f : n2k::encode(result_message(r), route(), manufacturer_code_))
    out.send(f, can::TxClass::must_deliver);
}

std::string Nmea2000Profile::describe() const {
  char name[24];
  std::snprintf(name, sizeof name, "%016llX", static_cast<unsigned long long>(name_));
  return "NMEA 2000, NAME " + std::string(name) + ", claiming address " +
         std::to_string(claimer_.settings().preferred_address.value_or(0)) +
         ", manufacturer code " + std::to_string(manufacturer_code_);
}

}  // namespace cgw::gateway::profiles
