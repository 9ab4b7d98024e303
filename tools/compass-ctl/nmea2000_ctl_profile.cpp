// The NMEA 2000 CtlProfile (docs/nmea2000.md): commands as CalibrationCommand (proprietary PGN
// 61184 addressed to the gateway, with the gateway's manufacturer code), acks as
// CalibrationCommandAck addressed back to the tool; heading from 127250, pitch and roll from
// 127257, field, raw field, calibration status and result from the proprietary PGNs (the result
// in two halves, 65286 and 65288, shown once both came), health from the Heartbeat 126993 and
// from whether 127250 carries a heading. Decoded with can/nmea2000's codecs only.
#include "calib/units.hpp"
#include "can/nmea2000/n2k_catalog.hpp"
#include "can/nmea2000/proprietary.hpp"
#include "can/nmea2000/standard_pgns.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"
#include "tools/compass-ctl/ctl_words.hpp"

namespace cgw::ctl {

namespace {

namespace n2k = can::n2k;
using can::MessageKind;
using n2k::N2kMessageKind;

// 127250 comes at 10 Hz: a second of it without a heading is a compass that is gone, not a gap.
constexpr double kHeadingMissingS = 1.0;

std::optional<double> deg(std::optional<double> rad) {
  return rad ? std::optional(calib::rad_to_deg(*rad)) : std::nullopt;
}

NetworkRules nmea2000_rules(std::uint16_t manufacturer_code) {
  NetworkRules r;
  r.manufacturer_code = manufacturer_code;
  r.gateway_function = 160;       // Heading Sensors
  r.gateway_vehicle_system = 40;  // device class: Steering and Control surfaces
  r.tool_function = 130;          // PC Gateway
  r.tool_vehicle_system = 25;     // device class: Inter/Intranetwork Device
  r.industry_group = 4;           // Marine
  r.tool_candidates = can::netmgmt::kNmea2000Candidates;
  return r;
}

class Nmea2000CtlProfile final : public NetworkCtlProfile {
 public:
  Nmea2000CtlProfile(std::uint8_t gateway_address, std::uint16_t manufacturer_code)
      : NetworkCtlProfile(gateway_address, nmea2000_rules(manufacturer_code)),
        manufacturer_(manufacturer_code) {}

  std::string_view name() const noexcept override { return "nmea2000"; }

  can_frame command_frame(const can::GatewayCommandMsg& m,
                          std::uint8_t tool) const noexcept override {
    return n2k::encode(m, n2k::N2kRoute{tool, gateway_, std::nullopt}, manufacturer_);
  }

  std::optional<can::GatewayCommandAckMsg> ack_in(const can_frame& f,
                                                  std::uint8_t tool) const noexcept override {
    const auto* spec = n2k::identify(f, manufacturer_, gateway_);
    if (!spec || spec->kind != N2kMessageKind::calibration_command_ack) return std::nullopt;
    const auto ack = n2k::decode_proprietary<can::GatewayCommandAckMsg>(f, manufacturer_);
    if (!ack || ack->id.destination != tool) return std::nullopt;
    return ack->message;
  }

  std::optional<MessageKind> fold(const can_frame& f, GatewayView& v, double now_s) override {
    const auto id = n2k::parse_can_id(f.can_id);
    if (!id || id->source != gateway_) return std::nullopt;
    const auto* spec = n2k::identify(f, manufacturer_, gateway_);
    if (!spec) return std::nullopt;
    std::optional<MessageKind> kind;
    switch (spec->kind) {
      case N2kMessageKind::vessel_heading: {
        const auto m = n2k::decode<n2k::VesselHeading>(f);
        if (!m) return std::nullopt;
        auto& h = heading(v);
        h.heading_deg = deg(m->message.heading_rad);
        h.reference = m->message.reference == n2k::DirectionReference::true_north
                          ? can::HeadingReference::true_north
                          : can::HeadingReference::magnetic;
        if (h.heading_deg) v.heading_value_s = now_s;
        kind = MessageKind::compass_heading;
        break;
      }
      case N2kMessageKind::attitude: {
        const auto m = n2k::decode<n2k::Attitude>(f);
        if (!m) return std::nullopt;
        auto& h = heading(v);
        h.pitch_deg = deg(m->message.pitch_rad);
        h.roll_deg = deg(m->message.roll_rad);
        break;
      }
      case N2kMessageKind::heartbeat: {
        const auto m = n2k::decode<n2k::Heartbeat>(f);
        if (!m) return std::nullopt;
        v.heartbeat = m->message;
        break;
      }
      case N2kMessageKind::calibration_status:
        if (!take(v.status, n2k::decode_proprietary<can::CalibrationStatusMsg>(f, manufacturer_))) {
          return std::nullopt;
        }
        kind = MessageKind::calibration_status;
        break;
      case N2kMessageKind::compass_field:
        if (!take(v.field, n2k::decode_proprietary<can::CompassFieldMsg>(f, manufacturer_))) {
          return std::nullopt;
        }
        kind = MessageKind::compass_field;
        break;
      case N2kMessageKind::compass_field_raw:
        if (!take(v.field_raw,
                  n2k::decode_proprietary<can::CompassFieldRawMsg>(f, manufacturer_))) {
          return std::nullopt;
        }
        kind = MessageKind::compass_field_raw;
        break;
      case N2kMessageKind::calibration_result: {
        const auto m = n2k::decode_calibration_result(f, manufacturer_);
        if (!m) return std::nullopt;
        pending_result_ = m->message;  // shown with its sigmas, which follow at once
        break;
      }
      case N2kMessageKind::calibration_result_sigma: {
        const auto m = n2k::decode_calibration_result_sigma(f, manufacturer_);
        if (!m) return std::nullopt;
        if (pending_result_ && pending_result_->quality == m->message.quality &&
            pending_result_->active == m->message.active) {
          can::CalibrationResultMsg r = *pending_result_;
          r.sigma_alpha_deg = m->message.sigma_alpha_deg;
          r.sigma_beta_deg = m->message.sigma_beta_deg;
          v.result = r;
          pending_result_.reset();
          kind = MessageKind::calibration_result;
        }
        break;
      }
      case N2kMessageKind::rate_of_turn:
      case N2kMessageKind::magnetic_variation:
        break;  // counted only
      case N2kMessageKind::calibration_command:
      case N2kMessageKind::calibration_command_ack:
      case N2kMessageKind::iso_acknowledgement:
      case N2kMessageKind::iso_request:
        return std::nullopt;
    }
    v.note(kind, spec->name, now_s);
    return kind;
  }

  std::vector<std::uint32_t> status_requests() const override {
    return {n2k::kPgnHeartbeat, n2k::kPgnCalibrationStatus, n2k::kPgnCalibrationResult};
  }

  bool status_complete(const GatewayView& v, double now_s) const override {
    return v.heartbeat && v.status && v.result && heading_judged(v, now_s);
  }

  HealthVerdict judge(const GatewayView& v, double now_s) const override {
    HealthVerdict out;
    if (!v.heartbeat && !v.of(MessageKind::compass_heading).count) return out;
    if (v.heartbeat) {
      const auto c = v.heartbeat->controller1_state;
      if (c == n2k::ControllerState::error_passive || c == n2k::ControllerState::bus_off) {
        out.faults.push_back("CAN bus: " + controller_state_words(c));
      }
      if (v.heartbeat->equipment_status == n2k::EquipmentStatus::fault) {
        out.faults.push_back("equipment status: fault (Heartbeat)");
      }
    }
    if (heading_judged(v, now_s) && !heading_fresh(v, now_s)) {
      out.faults.push_back(
          "compass: Vessel Heading carries no heading (the compass is silent, disconnected or "
          "failing)");
    }
    out.health = out.faults.empty() ? Health::healthy : Health::fault;
    return out;
  }

  std::string_view awaited() const noexcept override { return "its Heartbeat or Vessel Heading"; }

 private:
  static can::CompassHeadingMsg& heading(GatewayView& v) {
    if (!v.heading) v.heading = can::CompassHeadingMsg{};
    v.heading_flags_known = false;
    return *v.heading;
  }

  template <class M, class R>
  static bool take(std::optional<M>& slot, const std::optional<R>& received) {
    if (!received) return false;
    slot = received->message;
    return true;
  }

  static bool heading_fresh(const GatewayView& v, double now_s) {
    return v.heading_value_s && now_s - *v.heading_value_s <= kHeadingMissingS;
  }
  // A heading came, or 127250 has come without one for long enough to say so.
  static bool heading_judged(const GatewayView& v, double now_s) {
    if (heading_fresh(v, now_s)) return true;
    const auto& s = v.of(MessageKind::compass_heading);
    return !s.recent_s.empty() && s.recent_s.front() <= now_s - kHeadingMissingS;
  }

  std::uint16_t manufacturer_;
  std::optional<can::CalibrationResultMsg> pending_result_;
};

}  // namespace

std::unique_ptr<CtlProfile> make_nmea2000_profile(std::uint8_t gateway_address,
                                                  std::uint16_t manufacturer_code) {
  return std::make_unique<Nmea2000CtlProfile>(gateway_address, manufacturer_code);
}

}  // namespace cgw::ctl
