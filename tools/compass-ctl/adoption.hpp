// `compass-ctl adopt`'s reading of the gateway after AdoptMonitorEstimate was acked Ok: the
// gateway writes the monitor's estimate durably, applies it and announces it with a
// CalibrationResult (Active = Yes), or says Reason StorageFailed in a CalibrationStatus and
// keeps what was applied (docs/can-protocol.md). CalibrationResult is sent on events only, so the
// caller clears GatewayView::result before the command and the first one after it is the
// adopted calibration. Pure: a GatewayView in, a verdict and its words out. Angles in degrees.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tools/compass-ctl/gateway_view.hpp"

namespace cgw::ctl {

enum class Adoption : std::uint8_t {
  pending,         // nothing yet: keep listening
  adopted,         // the new calibration is applied (view.result)
  storage_failed,  // the file could not be written; the previous calibration stays applied
};

Adoption adoption_of(const GatewayView& v);

// The lines `adopt` prints for a verdict other than pending ("result: ...", "adopted: ...").
std::string render_adoption(Adoption a, const GatewayView& v);
// The --json events for it: "result" and "adopted" {alpha_deg, beta_deg}, or "error" {words}.
std::vector<nlohmann::ordered_json> adoption_events(Adoption a, const GatewayView& v);

}  // namespace cgw::ctl
