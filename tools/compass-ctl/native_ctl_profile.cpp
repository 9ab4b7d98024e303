// The native protocol's CtlProfile: can/messages.hpp frames at the gateway's node id, no address
// claim (docs/can-protocol.md). With 29-bit identifiers only an ack addressed to our tool address
// counts.
#include "tools/compass-ctl/ctl_profile.hpp"

namespace cgw::ctl {

namespace {

class NativeCtlProfile final : public CtlProfile {
 public:
  explicit NativeCtlProfile(can::IdScheme ids) : ids_(ids) {}

  std::string_view name() const noexcept override { return "native"; }
  std::uint8_t gateway() const noexcept override { return ids_.node_id; }
  void set_gateway(std::uint8_t address) noexcept override { ids_.node_id = address; }
  const NetworkRules* network() const noexcept override { return nullptr; }

  can_frame command_frame(const can::GatewayCommandMsg& m,
                          std::uint8_t tool) const noexcept override {
    return can::encode(m, ids_, tool);
  }

  std::optional<can::GatewayCommandAckMsg> ack_in(const can_frame& f,
                                                  std::uint8_t tool) const noexcept override {
    const auto id = can::identify(f.can_id, ids_);
    if (!id || id->kind != can::MessageKind::gateway_command_ack || id->node_id != ids_.node_id) {
      return std::nullopt;
    }
    if (ids_.extended && id->peer != tool) return std::nullopt;
    return can::decode<can::GatewayCommandAckMsg>(f, ids_);
  }

  std::optional<can::MessageKind> fold(const can_frame& f, GatewayView& v, double now_s) override {
    return v.apply(f, ids_, now_s);
  }

  std::vector<std::uint32_t> status_requests() const override { return {}; }
  bool status_complete(const GatewayView& v, double now_s) const override {
    return v.health && v.status && v.result && integrity_settled(v, now_s);
  }
  HealthVerdict judge(const GatewayView& v, double) const override {
    HealthVerdict out = ctl::judge(v);
    note_integrity(v, out);
    return out;
  }
  std::string_view awaited() const noexcept override { return "its GatewayHealth"; }

 private:
  can::IdScheme ids_;
};

}  // namespace

std::unique_ptr<CtlProfile> make_native_profile(can::IdScheme ids) {
  return std::make_unique<NativeCtlProfile>(ids);
}

}  // namespace cgw::ctl
