// The screens of `compass-ctl status` and `compass-ctl watch`, and the result of a calibration,
// as text and as JSON events (one object per event with --json). Pure: a GatewayView (and `now`,
// seconds on the clock the view was fed with) in, text out. Angles in degrees, field in µT.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tools/compass-ctl/command_exchange.hpp"
#include "tools/compass-ctl/ctl_words.hpp"
#include "tools/compass-ctl/gateway_view.hpp"
#include "tools/compass-ctl/progress_text.hpp"

namespace cgw::ctl {

// `awaited`: what was waited for when nothing came ("its GatewayHealth").
std::string render_status(const GatewayView& v, const HealthVerdict& verdict, double waited_s,
                          const std::string& where, std::string_view awaited = "its GatewayHealth");
nlohmann::ordered_json status_json(const GatewayView& v, const HealthVerdict& verdict,
                                   double waited_s);

std::string render_watch(const GatewayView& v, double now_s, const std::string& where);
nlohmann::ordered_json watch_json(const GatewayView& v, double now_s);

// "alpha 3.012° ± 0.021°, beta ..., quality good" and the reason in words.
std::string render_result(const can::CalibrationResultMsg& r,
                          const std::optional<can::CalibrationStatusMsg>& status);
nlohmann::ordered_json result_json(const can::CalibrationResultMsg& r,
                                   const std::optional<can::CalibrationStatusMsg>& status);

// The CompassIntegrity pages as --json shows them (in status, watch and adopt alike): "mount",
// "tilt", "disturbance", each with its numbers and its "words"; null before any page came.
nlohmann::ordered_json integrity_json(const GatewayView& v);

nlohmann::ordered_json ack_json(can::Opcode op, std::uint8_t sequence,
                                const CommandOutcome& outcome, const AckVerdict& verdict);
nlohmann::ordered_json progress_json(const ProgressSnapshot& s);

}  // namespace cgw::ctl
