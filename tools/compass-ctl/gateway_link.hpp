// compass-ctl's connection to one gateway: the CAN port, the gateway's identifiers, our tool
// address, the GatewayView fed with every frame received, and commands run through a
// CommandExchange (retried with the same Sequence on a missing ack). It only moves frames
// between the port and the pure parts; times are seconds since the link was opened.
#pragma once

#include <csignal>
#include <cstdint>
#include <functional>
#include <string>

#include "can/id_scheme.hpp"
#include "tools/compass-ctl/can_port.hpp"
#include "tools/compass-ctl/command_exchange.hpp"
#include "tools/compass-ctl/gateway_view.hpp"

namespace cgw::ctl {

// Set by the SIGINT handler compass-ctl installs (without SA_RESTART, so a wait ends at once).
extern volatile std::sig_atomic_t g_interrupted;

class GatewayLink {
 public:
  GatewayLink(const std::string& iface, can::IdScheme ids, std::uint8_t tool_address,
              RetryPolicy policy);

  double now() const { return monotonic_now_s() - start_s_; }
  GatewayView& view() { return view_; }
  const can::IdScheme& ids() const { return ids_; }

  // Receives into the view until `until_s` (link time), an interrupt, or `stop(kind)` returns
  // true for a frame just folded in. Returns true when stopped by `stop`.
  bool pump(double until_s, const std::function<bool(can::MessageKind)>& stop = {});

  // Sends a command and waits for its ack (frames keep feeding the view); an interrupt ends the
  // wait as "not answered".
  CommandOutcome command(can::Opcode op, std::int32_t argument);
  std::uint8_t last_sequence() const { return sequence_; }

  // Called for every frame folded into the view (its kind), in pump() and command() alike, and
  // with gateway_command_ack when a command's ack arrived: so a caller sees every frame that
  // followed the ack.
  void set_observer(std::function<void(can::MessageKind)> f) { observer_ = std::move(f); }

 private:
  CanPort port_;
  can::IdScheme ids_;
  std::uint8_t tool_;
  RetryPolicy policy_;
  GatewayView view_;
  double start_s_;
  std::uint8_t sequence_;
  std::function<void(can::MessageKind)> observer_;
};

}  // namespace cgw::ctl
