// calib's verdict and reason codes onto the wire enums of the native CAN protocol
// (can/protocol_enums.hpp). The two lists are matched by name ("too_few_samples" <->
// TooFewSamples) and the mapping is total: every calib code has its own wire value. A unit test
// iterates all calib codes and checks that each maps to the wire value of its name and that no
// two share one, so a code added to calib without a wire value fails the build (-Wswitch) and
// the test.
#pragma once

#include <span>

#include "calib/quality.hpp"
#include "calib/reason.hpp"
#include "can/protocol_enums.hpp"

namespace cgw::gateway {

can::Quality to_wire(calib::Quality q) noexcept;

can::Reason to_wire(calib::Reason r) noexcept;

// The first of `reasons` (calib lists the most important first); None when the list is empty.
can::Reason first_wire_reason(std::span<const calib::Reason> reasons) noexcept;

}  // namespace cgw::gateway
