// One GatewayCommand and its GatewayCommandAck, as a pure machine: start() gives the frame to
// send, on_frame() and on_tick() are fed with received frames and `now` (seconds, monotonic)
// and say when to send again — the same frame, same Sequence, so a gateway log shows one
// command tried several times — and when it is over (acked, or no answer after the last try).
// The profile (ctl_profile.hpp) frames the command and recognises the ack: with 29-bit
// identifiers only an ack addressed to our tool address counts.
#pragma once

#include <cstdint>
#include <optional>

#include <linux/can.h>

#include "can/protocol_enums.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"

namespace cgw::ctl {

struct RetryPolicy {
  double ack_timeout_s = 0.5;  // per attempt; the gateway answers within milliseconds
  int max_attempts = 4;
};

struct CommandOutcome {
  bool answered = false;
  can::CommandResult result = can::CommandResult::ok;  // when answered
  int attempts = 0;
};

struct ExchangeStep {
  std::optional<can_frame> send;       // (re)send this frame now
  std::optional<CommandOutcome> done;  // the exchange is over
};

class CommandExchange {
 public:
  // `profile` must outlive the exchange.
  CommandExchange(const CtlProfile& profile, std::uint8_t tool_address, RetryPolicy policy = {})
      : profile_(&profile), tool_(tool_address), policy_(policy) {}

  can_frame start(can::Opcode op, std::int32_t argument, std::uint8_t sequence, double now_s);
  ExchangeStep on_frame(const can_frame& f, double now_s);
  ExchangeStep on_tick(double now_s);

  bool running() const { return running_; }
  double deadline_s() const { return deadline_s_; }
  can::Opcode opcode() const { return op_; }
  std::uint8_t sequence() const { return sequence_; }
  int attempts() const { return attempts_; }

 private:
  const CtlProfile* profile_;
  std::uint8_t tool_;
  RetryPolicy policy_;
  can::Opcode op_ = can::Opcode::request_status;
  std::uint8_t sequence_ = 0;
  can_frame frame_{};
  int attempts_ = 0;
  double deadline_s_ = 0.0;
  bool running_ = false;
};

// Sequence numbers 0..254 (255 is not available), advancing per command.
constexpr std::uint8_t next_sequence(std::uint8_t s) noexcept {
  return s >= 254 ? std::uint8_t{0} : static_cast<std::uint8_t>(s + 1);
}

}  // namespace cgw::ctl
