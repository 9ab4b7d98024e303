// `compass-ctl adopt`: AdoptMonitorEstimate with the access key, its ack in words, then the
// calibration the gateway applied (or why it did not). A refusal because the monitor has no
// verdict yet is explained with the monitor's own state (its CompassIntegrity Mount page).
#include "can/number_text.hpp"
#include "tools/compass-ctl/adoption.hpp"
#include "tools/compass-ctl/ctl_commands.hpp"
#include "tools/compass-ctl/ctl_words.hpp"
#include "tools/compass-ctl/view_text.hpp"

namespace cgw::ctl {

namespace {

using can::MessageKind;

// The refusal's explanation: the monitor's state, from its Mount page (sent once a second).
void explain_refusal(GatewayLink& link, const Output& out) {
  auto& v = link.view();
  if (!v.integrity_mount) {
    link.pump(link.now() + kIntegrityWaitS,
              [&](MessageKind) { return v.integrity_mount.has_value(); });
  }
  if (!v.integrity_mount) return;
  const auto words = mount_words(*v.integrity_mount, v.result);
  out.text("mount: " + words + "\n");
  nlohmann::ordered_json e = {{"event", "integrity"}};
  e.update(integrity_json(v));
  out.event(e);
}

}  // namespace

int run_adopt(GatewayLink& link, const Output& out, const CommonSettings& c) {
  auto& v = link.view();
  // CalibrationResult is sent on events only: the first one after the ack is the adopted one.
  v.result.reset();
  CommandOutcome o;
  if (!report_command(link, out, can::Opcode::adopt_monitor_estimate, c.key.value_or(0), o)) {
    if (g_interrupted) return kExitInterrupted;
    if (!o.answered) return kExitNotSeen;
    if (o.result == can::CommandResult::rejected_in_state && !g_interrupted) {
      explain_refusal(link, out);
    }
    return kExitRefused;
  }
  if (adoption_of(v) == Adoption::pending) {
    link.pump(link.now() + c.timeout_s,
              [&](MessageKind) { return adoption_of(v) != Adoption::pending; });
  }
  if (g_interrupted) return kExitInterrupted;
  const Adoption a = adoption_of(v);
  for (const auto& e : adoption_events(a, v))
    out.event(e);
  out.text(render_adoption(a, v));
  switch (a) {
    case Adoption::adopted:
      return kExitOk;
    case Adoption::storage_failed:
      return kExitFault;
    case Adoption::pending:
      break;
  }
  const std::string words = "no CalibrationResult came within " +
                            can::fixed_decimal(c.timeout_s, 1) +
                            " s after the ack: see `compass-ctl status`";
  out.event({{"event", "error"}, {"words", words}});
  out.text(words + "\n");
  return kExitNotSeen;
}

}  // namespace cgw::ctl
