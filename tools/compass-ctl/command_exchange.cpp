#include "tools/compass-ctl/command_exchange.hpp"

namespace cgw::ctl {

can_frame CommandExchange::start(can::Opcode op, std::int32_t argument, std::uint8_t sequence,
                                 double now_s) {
  op_ = op;
  sequence_ = sequence;
  frame_ = profile_->command_frame(can::GatewayCommandMsg{op, sequence, argument}, tool_);
  attempts_ = 1;
  deadline_s_ = now_s + policy_.ack_timeout_s;
  running_ = true;
  return frame_;
}

ExchangeStep CommandExchange::on_frame(const can_frame& f, double now_s) {
  if (!running_) return {};
  const auto ack = profile_->ack_in(f, tool_);
  if (!ack || ack->sequence != sequence_ || ack->opcode != op_) return on_tick(now_s);
  running_ = false;
  return {std::nullopt, CommandOutcome{true, ack->result, attempts_}};
}

ExchangeStep CommandExchange::on_tick(double now_s) {
  if (!running_ || now_s < deadline_s_) return {};
  if (attempts_ >= policy_.max_attempts) {
    running_ = false;
    return {std::nullopt, CommandOutcome{false, can::CommandResult::ok, attempts_}};
  }
  ++attempts_;
  deadline_s_ = now_s + policy_.ack_timeout_s;
  return {frame_, std::nullopt};
}

}  // namespace cgw::ctl
