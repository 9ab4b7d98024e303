// Strict conversions of command-line text to values, shared by every configuration key so that
// "--baud 19200x" or "--declination nan" is rejected the same way everywhere. The whole text
// must be consumed; no locale, no leading/trailing blanks, no NaN or infinity.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace cgw::gateway {

// Decimal, or hexadecimal with a 0x/0X prefix; an optional leading '-' (decimal only).
std::optional<std::int64_t> parse_integer(std::string_view text) noexcept;

// A finite decimal floating-point number ("12", "-0.5", "1e-3").
std::optional<double> parse_finite_number(std::string_view text) noexcept;

// true/false, yes/no, on/off, 1/0 (lower case).
std::optional<bool> parse_boolean(std::string_view text) noexcept;

}  // namespace cgw::gateway
