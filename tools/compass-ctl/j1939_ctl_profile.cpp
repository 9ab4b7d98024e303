// The J1939 CtlProfile (docs/j1939.md): commands as GatewayCommand on Proprietary A 61184
// addressed to the gateway (native 8-byte payload), acks addressed back to the tool; the native
// messages on Proprietary B (heading, field, raw field, calibration status and result, health,
// counters, drops, the CompassIntegrity pages) decoded with can/j1939/native_payloads, 65256 and
// 61459 counted, DM1 (single frame or reassembled from BAM) giving the active DTCs, each in the
// words of can/j1939/gateway_dtcs.hpp. Health: the native GatewayHealth rule plus the DM1 DTCs
// of a fault (not those about the calibration: running uncompensated is no fault of the
// gateway, as with the native protocol; which DTCs are faults is dtc_is_fault's).
#include "can/j1939/diagnostics.hpp"
#include "can/j1939/j1939_codec.hpp"
#include "can/j1939/native_payloads.hpp"
#include "can/j1939/tp_bam_assembler.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"
#include "tools/compass-ctl/ctl_words.hpp"

namespace cgw::ctl {

namespace {

namespace j = can::j1939;
using can::MessageKind;

std::span<const std::uint8_t> payload_of(const can_frame& f) {
  return {f.data, std::min<std::size_t>(f.can_dlc, CAN_MAX_DLEN)};
}

template <class M>
bool take(std::optional<M>& slot, std::span<const std::uint8_t> payload) {
  const auto m = j::decode_native<M>(payload);
  if (!m) return false;
  slot = *m;
  return true;
}

bool take_native(MessageKind k, GatewayView& v, std::span<const std::uint8_t> p) {
  switch (k) {
    case MessageKind::compass_heading:
      return take(v.heading, p);
    case MessageKind::compass_field:
      return take(v.field, p);
    case MessageKind::compass_field_raw:
      return take(v.field_raw, p);
    case MessageKind::calibration_status:
      return take(v.status, p);
    case MessageKind::calibration_result:
      return take(v.result, p);
    case MessageKind::gateway_health:
      return take(v.health, p);
    case MessageKind::gateway_counters:
      return take(v.counters, p);
    case MessageKind::gateway_drops:
      return take(v.drops, p);
    case MessageKind::compass_integrity:  // one page per frame
      return take(v.integrity_mount, p) || take(v.integrity_tilt, p) ||
             take(v.integrity_disturbance, p);
    case MessageKind::gateway_command:
    case MessageKind::gateway_command_ack:
      return false;
  }
  return false;
}

NetworkRules j1939_rules(std::uint16_t manufacturer_code) {
  NetworkRules r;
  r.manufacturer_code = manufacturer_code;
  r.gateway_function = 130;  // the gateway's default j1939.function
  r.tool_function = 129;     // off-board diagnostic-service tool
  r.industry_group = 0;      // global
  r.tool_candidates = can::netmgmt::kJ1939SelfConfigurable;
  return r;
}

class J1939CtlProfile final : public NetworkCtlProfile {
 public:
  J1939CtlProfile(std::uint8_t gateway_address, std::uint16_t manufacturer_code)
      : NetworkCtlProfile(gateway_address, j1939_rules(manufacturer_code)) {}

  std::string_view name() const noexcept override { return "j1939"; }

  can_frame command_frame(const can::GatewayCommandMsg& m,
                          std::uint8_t tool) const noexcept override {
    const auto& spec = j::spec_for_native(MessageKind::gateway_command);
    return j::make_frame(j::id_for(spec, gateway_, tool), j::native_payload(m));
  }

  std::optional<can::GatewayCommandAckMsg> ack_in(const can_frame& f,
                                                  std::uint8_t tool) const noexcept override {
    const auto id = j::parse_can_id(f.can_id);
    if (!id || id->destination != tool) return std::nullopt;
    const auto* spec = j::identify(*id, gateway_);
    if (!spec || spec->kind != j::J1939MessageKind::gateway_command_ack) return std::nullopt;
    return j::decode_native<can::GatewayCommandAckMsg>(payload_of(f));
  }

  std::optional<MessageKind> fold(const can_frame& f, GatewayView& v, double now_s) override {
    const auto id = j::parse_can_id(f.can_id);
    if (!id || id->source != gateway_) return std::nullopt;
    const auto p = payload_of(f);
    if (id->pgn == j::kPgnDm1) return fold_dm1(p, v, now_s);
    if (id->pgn == j::kPgnTpConnectionManagement && id->destination == j::kGlobalAddress) {
      bam_.on_connection_management(id->source, p);
      return std::nullopt;
    }
    if (id->pgn == j::kPgnTpDataTransfer && id->destination == j::kGlobalAddress) {
      const auto step = bam_.on_data_transfer(id->source, p);
      if (step.kind == j::BamAssembler::Step::Kind::completed && step.pgn == j::kPgnDm1) {
        return fold_dm1(step.payload, v, now_s);
      }
      return std::nullopt;
    }
    const auto* spec = j::identify(*id, gateway_);
    if (!spec || !j::accepts_length(*spec, p.size())) return std::nullopt;
    if (spec->kind == j::J1939MessageKind::gateway_command ||
        spec->kind == j::J1939MessageKind::gateway_command_ack) {
      return std::nullopt;
    }
    std::optional<MessageKind> kind = spec->native;
    if (kind && !take_native(*kind, v, p)) return std::nullopt;
    if (kind == MessageKind::compass_heading && v.heading->heading_deg) v.heading_value_s = now_s;
    v.note(kind, spec->name, now_s);
    return kind;
  }

  std::vector<std::uint32_t> status_requests() const override {
    return {j::kPgnGatewayHealth, j::kPgnCalibrationStatus, j::kPgnCalibrationResult, j::kPgnDm1,
            j::kPgnCompassIntegrity};
  }

  bool status_complete(const GatewayView& v, double now_s) const override {
    return v.health && v.status && v.result && v.dm1 && integrity_settled(v, now_s);
  }

  HealthVerdict judge(const GatewayView& v, double) const override {
    HealthVerdict out = ctl::judge(v);
    if (out.health == Health::not_seen || !v.dm1) return out;
    for (const auto& d : v.dm1->active()) {
      (dtc_is_fault(d.spn, d.fmi) ? out.faults : out.notes).push_back(dtc_words(d.spn, d.fmi));
    }
    out.health = out.faults.empty() ? Health::healthy : Health::fault;
    return out;
  }

  std::string_view awaited() const noexcept override { return "its GatewayHealth"; }

 private:
  std::optional<MessageKind> fold_dm1(std::span<const std::uint8_t> p, GatewayView& v,
                                      double now_s) {
    const auto dm = j::decode_dm(p);
    if (!dm) return std::nullopt;
    v.dm1 = *dm;
    v.note(std::nullopt, "DM1", now_s);
    return std::nullopt;
  }

  j::BamAssembler bam_;
};

}  // namespace

std::unique_ptr<CtlProfile> make_j1939_profile(std::uint8_t gateway_address,
                                               std::uint16_t manufacturer_code) {
  return std::make_unique<J1939CtlProfile>(gateway_address, manufacturer_code);
}

}  // namespace cgw::ctl
