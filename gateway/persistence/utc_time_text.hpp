// UTC timestamps as text, "YYYY-MM-DDTHH:MM:SSZ" (RFC 3339 / ISO 8601, whole seconds), for the
// calibration file. Pure: the time is given, never read from a clock.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace cgw::gateway {

// Truncates to whole seconds (towards the past).
std::string format_utc(std::chrono::system_clock::time_point t);

// Exactly the format above (no fractions, no offsets other than Z); a valid calendar date in the
// years 1678..2261 (what a system_clock time point holds).
std::optional<std::chrono::system_clock::time_point> parse_utc(std::string_view text) noexcept;

}  // namespace cgw::gateway
