// calib's verdict and reason codes onto the wire enums of the native CAN protocol
// (can/protocol_enums.hpp). The two lists are matched by name ("too_few_samples" <->
// TooFewSamples); a unit test checks that every wire value whose name matches a calib code is
// the one chosen here, so a code added on either side cannot be silently mis-mapped.
#pragma once

#include <optional>
#include <span>

#include "calib/quality.hpp"
#include "calib/reason.hpp"
#include "can/protocol_enums.hpp"

namespace cgw::gateway {

can::Quality to_wire(calib::Quality q) noexcept;

// Empty for calib codes that have no wire value (yet).
std::optional<can::Reason> to_wire(calib::Reason r) noexcept;

// The first of `reasons` (calib lists the most important first) that has a wire value; none
// when there is no such reason.
can::Reason first_wire_reason(std::span<const calib::Reason> reasons) noexcept;

}  // namespace cgw::gateway
