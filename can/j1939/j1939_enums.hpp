// The discrete (enumerated) parameters of the J1939 PGNs the gateway sends, with the names the
// J1939 DBC's VAL_ tables and compass-decode show. Values are wire values; J1939-71's rule for
// 2-bit discrete parameters holds: 2 = error, 3 = not available ("NotAvailable" in the VAL_
// tables, added by the DBC writer, so the name functions below do not name 3).
#pragma once

#include <cstdint>
#include <string_view>

namespace cgw::can::j1939 {

// SPN 3323..3325 (61459 Slope Sensor Information): how far a measurement can be trusted.
enum class FigureOfMerit : std::uint8_t {
  fully_functional = 0,
  degraded = 1,
  error = 2,
  not_available = 3,
};

constexpr std::string_view wire_name(FigureOfMerit v) noexcept {
  switch (v) {
    case FigureOfMerit::fully_functional:
      return "FullyFunctional";
    case FigureOfMerit::degraded:
      return "Degraded";
    case FigureOfMerit::error:
      return "Error";
    case FigureOfMerit::not_available:
      return {};  // the writer's "NotAvailable"
  }
  return {};
}

constexpr std::string_view figure_of_merit_name(std::int64_t raw) noexcept {
  return raw >= 0 && raw <= 3 ? wire_name(static_cast<FigureOfMerit>(raw)) : std::string_view{};
}

// SPN 3326 Pitch and Roll Compensated, and other J1939 2-bit states: 0 No, 1 Yes, 2 Error.
constexpr std::string_view j1939_state_name(std::int64_t raw) noexcept {
  switch (raw) {
    case 0:
      return "No";
    case 1:
      return "Yes";
    case 2:
      return "Error";
    default:
      return {};
  }
}

// A DM1/DM2 lamp (J1939-73): 2 bits, 0 off, 1 on, 3 not available (2 is reserved).
enum class Lamp : std::uint8_t {
  off = 0,
  on = 1,
  not_available = 3,
};

constexpr std::string_view wire_name(Lamp v) noexcept {
  switch (v) {
    case Lamp::off:
      return "Off";
    case Lamp::on:
      return "On";
    case Lamp::not_available:
      return "NotAvailable";
  }
  return {};
}

}  // namespace cgw::can::j1939
