#include "tools/compass-ctl/gateway_link.hpp"

#include <algorithm>
#include <unistd.h>

namespace cgw::ctl {

volatile std::sig_atomic_t g_interrupted = 0;

GatewayLink::GatewayLink(const std::string& iface, CtlProfile& profile, std::uint8_t tool_address,
                         RetryPolicy policy)
    : port_(iface),
      profile_(&profile),
      tool_(tool_address),
      policy_(policy),
      start_s_(monotonic_now_s()),
      // Successive runs start at different sequence numbers, so a late ack of an earlier run's
      // command is not taken for ours.
      sequence_(static_cast<std::uint8_t>(static_cast<long long>(start_s_ * 1000.0) % 255)) {}

void GatewayLink::send_all(const std::vector<can_frame>& frames) {
  for (const auto& f : frames)
    port_.send(f);
}

std::optional<can::MessageKind> GatewayLink::take(const can_frame& f) {
  if (profile_->network()) {
    if (const auto c = claim_in(f)) claims_.push_back(*c);
    if (claim_) send_all(claim_->on_frame(f, now()));
  }
  const auto kind = profile_->fold(f, view_, now());
  if (kind && observer_) observer_(*kind);
  return kind;
}

std::optional<can_frame> GatewayLink::receive_until(double until_s) {
  double wait = until_s - now();
  if (claim_) {
    if (const auto w = claim_->next_wakeup_s()) wait = std::min(wait, *w - now());
  }
  const auto f = port_.receive(std::max(0.0, wait));
  if (claim_) send_all(claim_->on_tick(now()));
  return f;
}

bool GatewayLink::pump(double until_s, const std::function<bool(can::MessageKind)>& stop) {
  while (!g_interrupted) {
    if (until_s - now() <= 0) return false;
    const auto f = receive_until(until_s);
    if (!f) continue;
    const auto kind = take(*f);
    if (kind && stop && stop(*kind)) return true;
  }
  return false;
}

std::optional<std::uint8_t> GatewayLink::tool_address() const {
  if (!profile_->network()) return tool_;
  return claim_ ? claim_->address() : std::nullopt;
}

CommandOutcome GatewayLink::command(can::Opcode op, std::int32_t argument) {
  const auto tool = tool_address();
  if (!tool) return CommandOutcome{false, can::CommandResult::ok, 0};  // never unclaimed
  sequence_ = next_sequence(sequence_);
  CommandExchange ex(*profile_, *tool, policy_);
  port_.send(ex.start(op, argument, sequence_, now()));
  while (!g_interrupted) {
    const auto f = receive_until(ex.deadline_s());
    ExchangeStep step;
    if (f) {
      take(*f);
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

std::vector<ClaimSeen> GatewayLink::discover(double until_s) {
  const NetworkRules& rules = *profile_->network();
  const std::size_t first = claims_.size();
  port_.send(request_frame(can::netmgmt::kPgnAddressClaim, can::netmgmt::kNullAddress));
  std::optional<double> linger_until;
  while (!g_interrupted && now() < linger_until.value_or(until_s)) {
    const auto f = receive_until(linger_until.value_or(until_s));
    if (!f) continue;
    take(*f);
    if (!linger_until && !gateways_among(std::span(claims_).subspan(first), rules).empty()) {
      linger_until = std::min(until_s, now() + kDiscoveryLingerS);
    }
  }
  return gateways_among(std::span(claims_).subspan(first), rules);
}

bool GatewayLink::claim_tool_address(double until_s) {
  const NetworkRules& rules = *profile_->network();
  // Unique enough between two tools started at once: the pid and the clock's microseconds.
  const auto seed = static_cast<std::uint32_t>(::getpid()) ^
                    static_cast<std::uint32_t>(static_cast<long long>(start_s_ * 1e6));
  claim_.emplace(rules, tool_name(rules, seed), tool_);
  for (const auto& c : claims_)
    claim_->learn(c, now());
  send_all(claim_->start(now()));
  while (!g_interrupted && !claim_->address() && !claim_->lost() && now() < until_s) {
    if (const auto f = receive_until(until_s)) take(*f);
  }
  return claim_->address().has_value();
}

void GatewayLink::request(std::uint32_t pgn) {
  port_.send(
      request_frame(pgn, tool_address().value_or(can::netmgmt::kNullAddress), profile_->gateway()));
}

}  // namespace cgw::ctl
