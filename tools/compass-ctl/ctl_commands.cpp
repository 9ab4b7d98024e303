#include "tools/compass-ctl/ctl_commands.hpp"

#include <iostream>

#include "can/number_text.hpp"
#include "can/protocol_enum_names.hpp"
#include "tools/compass-ctl/ctl_words.hpp"
#include "tools/compass-ctl/progress_text.hpp"
#include "tools/compass-ctl/view_text.hpp"

namespace cgw::ctl {

namespace {

using can::CalibrationState;
using can::MessageKind;
using can::Opcode;

// After an ack: long enough for the CalibrationStatus the gateway sends on a state change.
constexpr double kStateSettleS = 0.6;

std::optional<CalibrationState> state_of(GatewayLink& link) {
  if (!link.view().status) return std::nullopt;
  return link.view().status->state;
}

int exit_for(const CommandOutcome& o, bool success) {
  if (success) return kExitOk;
  return o.answered ? kExitRefused : kExitNotSeen;
}

}  // namespace

bool report_command(GatewayLink& link, const Output& out, Opcode op, std::int32_t argument,
                    CommandOutcome& outcome) {
  const CommandOutcome o = link.command(op, argument);
  outcome = o;
  AckVerdict verdict;
  if (!o.answered) {
    verdict.words = std::string(can::wire_name(op)) + ": no answer from the gateway " + out.where +
                    " after " + std::to_string(o.attempts) + " attempts";
  } else {
    // A state change is announced by a CalibrationStatus right after the ack; a refusal
    // changes nothing, so the state that explains it is asked for.
    if (o.result != can::CommandResult::ok) link.command(Opcode::request_status, 0);
    const double until = link.now() + kStateSettleS;
    link.pump(until, [](MessageKind k) { return k == MessageKind::calibration_status; });
    verdict = interpret_ack(op, o.result, o.attempts, state_of(link));
    if (o.attempts > 1 && o.result == can::CommandResult::ok) {
      verdict.words += " (after " + std::to_string(o.attempts) + " attempts: earlier acks lost)";
    }
  }
  out.event(ack_json(op, link.last_sequence(), o, verdict));
  out.text(verdict.words + "\n");
  return verdict.success;
}

void Output::event(const nlohmann::ordered_json& j) const {
  if (json) *out << j.dump() << std::endl;
}

void Output::text(const std::string& s) const {
  if (!json) *out << s << std::flush;
}

namespace {

std::string hex_name(std::uint64_t name) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string s = "0x";
  for (int shift = 60; shift >= 0; shift -= 4)
    s += kDigits[(name >> shift) & 0xF];
  return s;
}

// The longest a claim of the tool's address may take: 250 ms per contested address, a few.
constexpr double kToolClaimAllowanceS = 2.0;

}  // namespace

int find_gateway(GatewayLink& link, const Output& out, const CommonSettings& c,
                 std::optional<std::uint8_t> given, bool claim) {
  auto& profile = link.profile();
  if (given) {
    // Still ask for the claims: the tool must know which addresses are taken before it claims.
    if (claim) link.discover(link.now() + kDiscoveryLingerS);
  } else {
    const auto found = link.discover(c.timeout_s);
    if (g_interrupted) return kExitInterrupted;
    if (found.empty()) {
      const std::string words = "no compass-gateway claimed an address within " +
                                can::fixed_decimal(link.now(), 1) + " s (" +
                                std::string(profile.name()) + " NAME with manufacturer code " +
                                std::to_string(profile.network()->manufacturer_code) +
                                "); give its address with --node-id";
      out.event({{"event", "error"}, {"words", words}});
      out.text(words + "\n");
      return kExitNotSeen;
    }
    if (found.size() > 1) {
      std::string words = std::to_string(found.size()) + " compass-gateways on the bus, at";
      for (const auto& g : found)
        words += " " + std::to_string(g.address) + " (NAME " + hex_name(g.name) + ")";
      words += ": say which with --node-id";
      out.event({{"event", "error"}, {"words", words}});
      std::cerr << "compass-ctl: " << words << "\n";
      return kExitUsage;
    }
    profile.set_gateway(found.front().address);
    out.event({{"event", "gateway"},
               {"address", found.front().address},
               {"name", hex_name(found.front().name)}});
  }
  if (!claim) return kExitOk;
  if (!link.claim_tool_address(link.now() + kToolClaimAllowanceS)) {
    if (g_interrupted) return kExitInterrupted;
    const std::string words =
        "could not claim an address for the tool (all taken by higher-priority NAMEs)";
    out.event({{"event", "error"}, {"words", words}});
    out.text(words + "\n");
    return kExitNotSeen;
  }
  out.event({{"event", "tool_address"}, {"address", *link.tool_address()}});
  return kExitOk;
}

int run_status(GatewayLink& link, const Output& out, const CommonSettings& c) {
  auto& v = link.view();
  auto& profile = link.profile();
  if (profile.network()) {
    // Requests from the null address: status only listens, it claims no address.
    for (const auto pgn : profile.status_requests())
      link.request(pgn);
  } else {
    // RequestStatus makes the gateway send CalibrationStatus and CalibrationResult now; its ack
    // is not needed (an old gateway is still judged by its GatewayHealth).
    link.command(Opcode::request_status, 0);
  }
  link.pump(c.timeout_s, [&](MessageKind) { return profile.status_complete(v, link.now()); });
  const HealthVerdict verdict = profile.judge(v, link.now());
  const double waited =
      verdict.health == Health::not_seen
          ? link.now()
          : v.of(MessageKind::gateway_health).last_s.value_or(v.first_seen_s.value_or(link.now()));
  out.event(status_json(v, verdict, waited));
  out.text(render_status(v, verdict, waited, out.where, profile.awaited()));
  switch (verdict.health) {
    case Health::healthy:
      return kExitOk;
    case Health::not_seen:
      return kExitNotSeen;
    case Health::fault:
      return kExitFault;
  }
  return kExitFault;
}

int run_simple_command(GatewayLink& link, const Output& out, Opcode op, std::int32_t argument) {
  CommandOutcome o;
  const bool ok = report_command(link, out, op, argument, o);
  return exit_for(o, ok);
}

int run_watch(GatewayLink& link, const Output& out, double duration_s) {
  std::size_t shown = 0;
  double next = 0.0;
  const double period = out.terminal ? 0.25 : 1.0;
  while (!g_interrupted && (duration_s <= 0.0 || link.now() < duration_s)) {
    link.pump(next);
    if (g_interrupted) break;
    next = link.now() + period;
    const std::string screen = render_watch(link.view(), link.now(), out.where);
    if (out.json) {
      out.event(watch_json(link.view(), link.now()));
    } else if (out.terminal) {
      *out.out << redraw_in_place(shown, screen) << std::flush;
      shown = line_count(screen);
    } else {
      *out.out << screen << std::flush;
    }
  }
  return link.view().first_seen_s ? kExitOk : kExitNotSeen;
}

}  // namespace cgw::ctl
