// compass-ctl's connection to one gateway: the CAN port, the gateway's profile (ctl_profile.hpp:
// its framing and decoding), our tool address, the GatewayView fed with every frame received,
// and commands run through a CommandExchange (retried with the same Sequence on a missing ack).
// On NMEA 2000 and J1939 it also finds the gateway by its NAME and claims the tool's address
// (bus_address.hpp), and keeps defending that claim while it runs. It only moves frames between
// the port and the pure parts; times are seconds since the link was opened.
#pragma once

#include <csignal>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tools/compass-ctl/bus_address.hpp"
#include "tools/compass-ctl/can_port.hpp"
#include "tools/compass-ctl/command_exchange.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"
#include "tools/compass-ctl/gateway_view.hpp"

namespace cgw::ctl {

// Set by the SIGINT handler compass-ctl installs (without SA_RESTART, so a wait ends at once).
extern volatile std::sig_atomic_t g_interrupted;

// After the first gateway's claim, how long discovery listens for a second one.
inline constexpr double kDiscoveryLingerS = 0.3;

class GatewayLink {
 public:
  // `profile` must outlive the link.
  GatewayLink(const std::string& iface, CtlProfile& profile, std::uint8_t tool_address,
              RetryPolicy policy);

  double now() const { return monotonic_now_s() - start_s_; }
  GatewayView& view() { return view_; }
  CtlProfile& profile() { return *profile_; }

  // Receives into the view until `until_s` (link time), an interrupt, or `stop(kind)` returns
  // true for a frame just folded in. Returns true when stopped by `stop`.
  bool pump(double until_s, const std::function<bool(can::MessageKind)>& stop = {});

  // Sends a command and waits for its ack (frames keep feeding the view); an interrupt ends the
  // wait as "not answered". On NMEA 2000 and J1939 the tool's address must be claimed first.
  CommandOutcome command(can::Opcode op, std::int32_t argument);
  std::uint8_t last_sequence() const { return sequence_; }

  // NMEA 2000 / J1939: a Request for Address Claim from the null address, then the claims until
  // `until_s`, or kDiscoveryLingerS after the first gateway's: the gateways among them.
  std::vector<ClaimSeen> discover(double until_s);
  // NMEA 2000 / J1939: claims the tool's address (knowing the claims seen so far); false when
  // none stood by `until_s` (all taken, or interrupted).
  bool claim_tool_address(double until_s);
  // The address commands go from: the claimed one, or --tool-address on the native bus.
  std::optional<std::uint8_t> tool_address() const;
  // NMEA 2000 / J1939: an ISO Request for `pgn` to the gateway, from the tool's address or (not
  // claimed: status and watch only listen) the null address.
  void request(std::uint32_t pgn);

  // Called for every frame folded into the view (its kind), in pump() and command() alike, and
  // with gateway_command_ack when a command's ack arrived: so a caller sees every frame that
  // followed the ack.
  void set_observer(std::function<void(can::MessageKind)> f) { observer_ = std::move(f); }

 private:
  // Folds a received frame in and lets the tool's claim answer claims and requests.
  std::optional<can::MessageKind> take(const can_frame& f);
  // The next frame, waiting at most until `until_s` (and the claim machine's next tick).
  std::optional<can_frame> receive_until(double until_s);
  void send_all(const std::vector<can_frame>& frames);

  CanPort port_;
  CtlProfile* profile_;
  std::uint8_t tool_;
  RetryPolicy policy_;
  GatewayView view_;
  double start_s_;
  std::uint8_t sequence_;
  std::function<void(can::MessageKind)> observer_;
  std::vector<ClaimSeen> claims_;
  std::optional<ToolClaim> claim_;
};

}  // namespace cgw::ctl
