// `compass-ctl calibrate`: StartCalibration, the live progress, the result in words, commit or
// not, and AbortCalibration on Ctrl-C. The session itself runs in the gateway; this follows its
// CalibrationStatus and CalibrationResult frames.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "can/protocol_enum_names.hpp"
#include "tools/compass-ctl/ctl_commands.hpp"
#include "tools/compass-ctl/ctl_words.hpp"
#include "tools/compass-ctl/progress_text.hpp"
#include "tools/compass-ctl/session_report.hpp"
#include "tools/compass-ctl/view_text.hpp"

namespace cgw::ctl {

namespace {

using can::CalibrationState;
using can::MessageKind;
using can::Opcode;

// The session's own timeout plus the time the gateway needs to compute and answer.
constexpr double kComputeAllowanceS = 15.0;
constexpr double kRedrawPeriodS = 0.2;

bool finished(CalibrationState s) {
  return s == CalibrationState::ready || s == CalibrationState::failed;
}

int abort_after_interrupt(GatewayLink& link, const Output& out) {
  g_interrupted = 0;  // the abort itself must be sent and its ack awaited
  out.text("\ninterrupted: aborting the calibration\n");
  out.event({{"event", "interrupted"}});
  const CommandOutcome o = link.command(Opcode::abort_calibration, 0);
  link.pump(link.now() + 0.6, [](MessageKind k) { return k == MessageKind::calibration_status; });
  const auto st = link.view().status ? std::optional(link.view().status->state) : std::nullopt;
  const AckVerdict v = o.answered
                           ? interpret_ack(Opcode::abort_calibration, o.result, o.attempts, st)
                           : AckVerdict{false, "AbortCalibration: no answer"};
  out.event(ack_json(Opcode::abort_calibration, link.last_sequence(), o, v));
  out.text(v.words + "\n");
  return kExitInterrupted;
}

void write_report(const std::string& path, const SessionRecorder& rec,
                  const std::optional<can::CalibrationResultMsg>& result,
                  const can::CalibrationStatusMsg& status, const Output& out) {
  const auto rep = render_session_report(rec.samples(), result, status,
                                         "compass-ctl calibration report — gateway " + out.where,
                                         report_format_for(path));
  std::ofstream f(path);
  f << rep.text;
  f.close();
  if (!f) {
    out.text("cannot write the report '" + path + "': " + std::strerror(errno) + "\n");
    out.event({{"event", "error"}, {"words", "cannot write the report " + path}});
    return;
  }
  out.text("report: " + path + " (" + std::to_string(rec.samples().size()) +
           " CompassFieldRaw frames)\n");
  out.event({{"event", "report"}, {"path", path}, {"samples", rec.samples().size()}});
}

bool ask_commit(const Output& out) {
  *out.out << "Commit? [y/N] " << std::flush;
  std::string answer;
  if (!std::getline(std::cin, answer) || g_interrupted) return false;
  return !answer.empty() && (answer[0] == 'y' || answer[0] == 'Y');
}

}  // namespace

int run_calibrate(GatewayLink& link, const Output& out, const CommonSettings& c,
                  const CalibrateSettings& s) {
  auto& v = link.view();
  // The session's samples are the CompassFieldRaw frames from the StartCalibration ack until
  // the gateway stops collecting: recorded from the ack on, whatever the tool is doing.
  SessionRecorder recorder;
  bool recording = false, recorded = false;
  link.set_observer([&](MessageKind k) {
    if (k == MessageKind::gateway_command_ack && !recorded) {
      recording = recorded = true;  // the first ack is StartCalibration's
    } else if (k == MessageKind::calibration_status && recording && v.status &&
               v.status->state != CalibrationState::collecting) {
      recording = false;
    } else if (k == MessageKind::compass_field_raw && recording && v.field_raw) {
      recorder.add(*v.field_raw, link.now());
    }
  });
  CommandOutcome start;
  if (!report_command(link, out, Opcode::start_calibration, s.session_timeout_s, start)) {
    if (g_interrupted) return kExitInterrupted;
    return start.answered ? kExitRefused : kExitNotSeen;
  }
  const double started = link.now();
  // Only results from now on belong to this session (the one applied so far is active).
  v.result.reset();
  const double give_up = started + s.session_timeout_s + kComputeAllowanceS;

  ProgressLines lines;
  SectorRose rose;
  bool seen_collecting = false;
  bool said_computing = false;
  std::size_t shown = 0;
  double next_redraw = 0.0;
  const std::string title = "compass-ctl calibrate — gateway " + out.where +
                            " — turn the carrier through a full circle (Ctrl-C aborts)";
  while (true) {
    bool status_came = false;
    link.pump(std::min(give_up, link.now() + kRedrawPeriodS), [&](MessageKind k) {
      if (k == MessageKind::compass_heading && v.heading && v.heading->heading_deg &&
          seen_collecting) {
        rose.add(*v.heading->heading_deg);
      }
      if (k == MessageKind::calibration_status) {
        status_came = true;
        return true;
      }
      return false;
    });
    if (g_interrupted) return abort_after_interrupt(link, out);
    if (link.now() >= give_up) {
      out.text("the gateway did not finish the calibration in time\n");
      out.event({{"event", "error"}, {"words", "calibration not finished in time"}});
      return kExitNotSeen;
    }
    if (!v.status) continue;
    const auto state = v.status->state;
    if (state == CalibrationState::collecting) seen_collecting = true;
    if (!seen_collecting) continue;
    const ProgressSnapshot snap{*v.status, v.heading ? v.heading->heading_deg : std::nullopt,
                                s.session_timeout_s - (link.now() - started)};
    if (status_came && (!out.terminal || out.json)) {
      if (auto line = lines.on_status(snap)) {
        out.text(*line + "\n");
        out.event(progress_json(snap));
      }
    }
    if (out.terminal && !out.json && (status_came || link.now() >= next_redraw)) {
      const std::string screen = render_progress_screen(snap, rose, title, out.color);
      *out.out << redraw_in_place(shown, screen) << std::flush;
      shown = line_count(screen);
      next_redraw = link.now() + kRedrawPeriodS;
    }
    if (finished(state)) break;
    if (state == CalibrationState::computing && !said_computing) {
      said_computing = true;
      if (!out.terminal) out.text("computing the result\n");
    }
  }

  // The result frame comes with the state change (before or after its CalibrationStatus); ask
  // for it if it does not come by itself.
  const auto final_status = *v.status;
  const auto have_result = [&] { return v.result && !v.result->active; };
  if (!have_result()) {
    link.pump(link.now() + 1.5, [&](MessageKind) { return have_result(); });
  }
  if (!have_result() && !g_interrupted) {
    link.command(Opcode::request_status, 0);
    link.pump(link.now() + c.timeout_s, [&](MessageKind) { return have_result(); });
  }
  if (g_interrupted) return abort_after_interrupt(link, out);
  if (have_result()) {
    out.event(result_json(*v.result, final_status));
    out.text(render_result(*v.result, final_status));
  } else {
    out.text("no CalibrationResult received\n");
  }
  if (!s.report_path.empty()) {
    write_report(s.report_path, recorder,
                 have_result() ? v.result : std::optional<can::CalibrationResultMsg>{},
                 final_status, out);
  }
  if (final_status.state == CalibrationState::failed) {
    out.text("calibration failed: " +
             reason_words(final_status.reason, final_status.coverage_deg, false) +
             "\nthe previous calibration stays in effect\n");
    return kExitFault;
  }

  bool commit = s.commit.value_or(false);
  if (!s.commit && out.interactive && !out.json) commit = ask_commit(out);
  if (g_interrupted) return abort_after_interrupt(link, out);
  if (!commit) {
    out.text(
        "not committed: the result stays Ready until the next StartCalibration; the "
        "previous calibration stays in effect\n");
    out.event({{"event", "not_committed"}});
    return kExitOk;
  }
  CommandOutcome o;
  if (!report_command(link, out, Opcode::commit_calibration, c.key.value_or(0), o)) {
    return o.answered ? kExitRefused : kExitNotSeen;
  }
  // The committed result comes back with Active = Yes (maybe already while the ack settled).
  link.pump(link.now() + c.timeout_s, [&](MessageKind) { return v.result && v.result->active; });
  if (v.result && v.result->active) {
    out.event({{"event", "committed"},
               {"alpha_deg", v.result->alpha_deg ? nlohmann::ordered_json(*v.result->alpha_deg)
                                                 : nlohmann::ordered_json(nullptr)},
               {"beta_deg", v.result->beta_deg ? nlohmann::ordered_json(*v.result->beta_deg)
                                               : nlohmann::ordered_json(nullptr)}});
    out.text("committed: the new calibration is applied and stored\n");
  }
  return kExitOk;
}

}  // namespace cgw::ctl
