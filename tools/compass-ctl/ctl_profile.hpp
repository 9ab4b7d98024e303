// compass-ctl's seam between the commands and the gateway's network profile (native, NMEA 2000,
// J1939; docs/compass-ctl.md "Profiles"): how a command is framed to the gateway and its ack
// recognised, how a received frame is folded into the GatewayView, what `status` asks for and
// how it judges the gateway's health. The commands (ctl_commands.hpp) speak only to this
// interface. Each profile decodes with its own codec of can/ (one codec per wire format) and
// names messages as its catalog does. Pure: frames and `now` (seconds, monotonic) in, no sockets.
//
// The network-managed profiles (NMEA 2000, J1939) also say how the gateway is recognised by its
// NAME (discovery) and what NAME and address range the tool claims (bus_address.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <linux/can.h>

#include "can/id_scheme.hpp"
#include "can/messages.hpp"
#include "can/netmgmt/address_claimer.hpp"
#include "tools/compass-ctl/gateway_view.hpp"

namespace cgw::ctl {

// How the gateway's NAME is told apart from other nodes' and what the tool claims with.
struct NetworkRules {
  // The gateway: a NAME with this manufacturer code, function and (NMEA 2000) device class.
  std::uint16_t manufacturer_code = 0;
  std::uint8_t gateway_function = 0;
  std::optional<std::uint8_t> gateway_vehicle_system;  // N2K "device class"; J1939: any
  // The tool's own NAME fields (identity number chosen at run time) and where it may move.
  std::uint8_t tool_function = 0;
  std::uint8_t tool_vehicle_system = 0;
  std::uint8_t industry_group = 0;
  can::netmgmt::AddressRange tool_candidates{};
};

class CtlProfile {
 public:
  virtual ~CtlProfile() = default;

  virtual std::string_view name() const noexcept = 0;
  // The gateway's node id (native) or source address (NMEA 2000, J1939).
  virtual std::uint8_t gateway() const noexcept = 0;
  virtual void set_gateway(std::uint8_t address) noexcept = 0;
  // nullptr for the native protocol (no address claim, no NAMEs).
  virtual const NetworkRules* network() const noexcept = 0;

  // The command frame from the tool at `tool` to the gateway.
  virtual can_frame command_frame(const can::GatewayCommandMsg& m,
                                  std::uint8_t tool) const noexcept = 0;
  // The ack `f` carries when it is the gateway's answer to the tool at `tool`; nullopt for any
  // other frame (another node's, another tool's ack, not an ack).
  virtual std::optional<can::GatewayCommandAckMsg> ack_in(const can_frame& f,
                                                          std::uint8_t tool) const noexcept = 0;

  // Folds one frame into `v` (counting it under its catalog name); returns the native message
  // kind it updated (nullopt: not the gateway's, an ack, or a message with no native twin).
  virtual std::optional<can::MessageKind> fold(const can_frame& f, GatewayView& v,
                                               double now_s) = 0;

  // `status`: the PGNs to request (ISO Request from the null address) so that their answers come
  // now instead of after their period; the native protocol uses RequestStatus instead (empty).
  virtual std::vector<std::uint32_t> status_requests() const = 0;
  // Whether `v` holds what judge() needs (status waits for it, up to --timeout).
  virtual bool status_complete(const GatewayView& v, double now_s) const = 0;
  virtual HealthVerdict judge(const GatewayView& v, double now_s) const = 0;
  // What `status` waited for when it saw nothing ("its GatewayHealth").
  virtual std::string_view awaited() const noexcept = 0;
};

// What the NMEA 2000 and J1939 profiles share: the gateway's address and the NAME rules.
class NetworkCtlProfile : public CtlProfile {
 public:
  std::uint8_t gateway() const noexcept final { return gateway_; }
  void set_gateway(std::uint8_t address) noexcept final { gateway_ = address; }
  const NetworkRules* network() const noexcept final { return &rules_; }

 protected:
  NetworkCtlProfile(std::uint8_t gateway_address, const NetworkRules& rules)
      : gateway_(gateway_address), rules_(rules) {}

  std::uint8_t gateway_;
  NetworkRules rules_;
};

std::unique_ptr<CtlProfile> make_native_profile(can::IdScheme ids);
std::unique_ptr<CtlProfile> make_nmea2000_profile(std::uint8_t gateway_address,
                                                  std::uint16_t manufacturer_code);
std::unique_ptr<CtlProfile> make_j1939_profile(std::uint8_t gateway_address,
                                               std::uint16_t manufacturer_code);

}  // namespace cgw::ctl
