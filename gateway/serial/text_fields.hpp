// Small pure helpers the line parsers share: screening a line for the checks every protocol
// makes (empty, too long, non-printable), splitting it into fields without allocating, and
// strict number parsing. Numbers follow the form compasses send, [+-]digits[.digits]: no
// exponent, no "inf"/"nan", no hex, so "1e999" is not a number rather than an overflow.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "gateway/serial/parse_result.hpp"

namespace cgw::serial {

// Returns the reason a line fails the common checks, or nothing when it passes. `line` excludes
// the terminator (the framer strips CR/LF).
std::optional<RejectReason> screen_line(std::string_view line) noexcept;

std::string_view trim_spaces(std::string_view text) noexcept;

// Splits `text` at every `sep` into `out`. Returns the number of fields, or nothing when there
// are more than `out.size()`. An empty text is one empty field.
std::optional<std::size_t> split_fields(std::string_view text, char sep,
                                        std::span<std::string_view> out) noexcept;

// Strict decimal number (see above), surrounding spaces allowed. Nothing if not of that form.
std::optional<double> parse_decimal(std::string_view text) noexcept;

// Strict signed integer [+-]digits, surrounding spaces allowed, |value| < 1e18.
std::optional<std::int64_t> parse_integer(std::string_view text) noexcept;

// A numeric field checked against its physical range: a value, or the reason it is unusable
// (not_a_number, out_of_range). A nullable field that is empty has neither.
struct FieldValue {
  std::optional<double> value;
  std::optional<RejectReason> error;
};
FieldValue parse_nullable(std::string_view text, double low, double high) noexcept;
// As parse_nullable, but an empty field is not_a_number.
FieldValue parse_required(std::string_view text, double low, double high) noexcept;

bool iequals(std::string_view a, std::string_view b) noexcept;
bool istarts_with(std::string_view text, std::string_view prefix) noexcept;

}  // namespace cgw::serial
