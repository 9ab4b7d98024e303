#include "gateway/serial/text_fields.hpp"

#include <charconv>
#include <cmath>

#include "gateway/serial/physical_limits.hpp"

namespace cgw::serial {
namespace {

constexpr std::size_t kMaxNumberLength = 32;  // longer digit strings are not a sensor's output

bool is_digit(char c) noexcept {
  return c >= '0' && c <= '9';
}

char to_lower(char c) noexcept {
  return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
}

// Strips one leading sign; returns the rest and whether the sign was '-'.
std::string_view strip_sign(std::string_view t, bool& negative) noexcept {
  negative = false;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    negative = t.front() == '-';
    t.remove_prefix(1);
  }
  return t;
}

}  // namespace

std::optional<RejectReason> screen_line(std::string_view line) noexcept {
  if (line.size() > kMaxLineLength) return RejectReason::too_long;
  for (char c : line) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7E) return RejectReason::non_printable;
  }
  if (trim_spaces(line).empty()) return RejectReason::empty;
  return std::nullopt;
}

std::string_view trim_spaces(std::string_view text) noexcept {
  while (!text.empty() && text.front() == ' ')
    text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ')
    text.remove_suffix(1);
  return text;
}

std::optional<std::size_t> split_fields(std::string_view text, char sep,
                                        std::span<std::string_view> out) noexcept {
  std::size_t n = 0;
  while (true) {
    if (n == out.size()) return std::nullopt;
    const std::size_t at = text.find(sep);
    out[n++] = text.substr(0, at);
    if (at == std::string_view::npos) return n;
    text.remove_prefix(at + 1);
  }
}

std::optional<double> parse_decimal(std::string_view text) noexcept {
  text = trim_spaces(text);
  if (text.empty() || text.size() > kMaxNumberLength) return std::nullopt;
  bool negative = false;
  const std::string_view body = strip_sign(text, negative);
  std::size_t digits = 0;
  std::size_t dots = 0;
  for (char c : body) {
    if (is_digit(c)) {
      ++digits;
    } else if (c == '.') {
      ++dots;
    } else {
      return std::nullopt;
    }
  }
  if (digits == 0 || dots > 1) return std::nullopt;
  double value = 0.0;
  const auto [ptr, ec] =
      std::from_chars(body.data(), body.data() + body.size(), value, std::chars_format::fixed);
  if (ec != std::errc{} || ptr != body.data() + body.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return negative ? -value : value;
}

std::optional<std::int64_t> parse_integer(std::string_view text) noexcept {
  text = trim_spaces(text);
  bool negative = false;
  const std::string_view body = strip_sign(text, negative);
  if (body.empty() || body.size() > 18) return std::nullopt;
  for (char c : body) {
    if (!is_digit(c)) return std::nullopt;
  }
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(body.data(), body.data() + body.size(), value);
  if (ec != std::errc{} || ptr != body.data() + body.size()) return std::nullopt;
  return negative ? -value : value;
}

FieldValue parse_nullable(std::string_view text, double low, double high) noexcept {
  if (trim_spaces(text).empty()) return {};
  return parse_required(text, low, high);
}

FieldValue parse_required(std::string_view text, double low, double high) noexcept {
  const auto v = parse_decimal(text);
  if (!v) return {std::nullopt, RejectReason::not_a_number};
  if (*v < low || *v > high) return {std::nullopt, RejectReason::out_of_range};
  return {*v, std::nullopt};
}

bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (to_lower(a[i]) != to_lower(b[i])) return false;
  }
  return true;
}

bool istarts_with(std::string_view text, std::string_view prefix) noexcept {
  return text.size() >= prefix.size() && iequals(text.substr(0, prefix.size()), prefix);
}

}  // namespace cgw::serial
