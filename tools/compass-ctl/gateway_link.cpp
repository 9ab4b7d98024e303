#include "tools/compass-ctl/gateway_link.hpp"

namespace cgw::ctl {

volatile std::sig_atomic_t g_interrupted = 0;

GatewayLink::GatewayLink(const std::string& iface, can::IdScheme ids, std::uint8_t tool_address,
                         RetryPolicy policy)
    : port_(iface),
      ids_(ids),
      tool_(tool_address),
      policy_(policy),
      start_s_(monotonic_now_s()),
      // Successive runs start at different sequence numbers, so a late ack of an earlier run's
      // command is not taken for ours.
      sequence_(static_cast<std::uint8_t>(static_cast<long long>(start_s_ * 1000.0) % 255)) {}

bool GatewayLink::pump(double until_s, const std::function<bool(can::MessageKind)>& stop) {
  while (!g_interrupted) {
    const double left = until_s - now();
    if (left <= 0) return false;
    const auto f = port_.receive(left);
    if (!f) continue;
    const auto kind = view_.apply(*f, ids_, now());
    if (kind && observer_) observer_(*kind);
    if (kind && stop && stop(*kind)) return true;
  }
  return false;
}

CommandOutcome GatewayLink::command(can::Opcode op, std::int32_t argument) {
  sequence_ = next_sequence(sequence_);
  CommandExchange ex(ids_, tool_, policy_);
  port_.send(ex.start(op, argument, sequence_, now()));
  while (!g_interrupted) {
    const auto f = port_.receive(ex.deadline_s() - now());
    ExchangeStep step;
    if (f) {
      const auto kind = view_.apply(*f, ids_, now());
      if (kind && observer_) observer_(*kind);
      step = ex.on_frame(*f, now());
    } else {
      step = ex.on_tick(now());
    }
    if (step.send) port_.send(*step.send);
    if (step.done) {
      if (step.done->answered && observer_) observer_(can::MessageKind::gateway_command_ack);
      return *step.done;
    }
  }
  return CommandOutcome{false, can::CommandResult::ok, ex.attempts()};
}

}  // namespace cgw::ctl
