// The text names of the configuration's enumerated settings, as they appear in the TOML file,
// on the command line and in docs/configuration.md. One table per enum, so parsing, printing
// and the --help text cannot disagree.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "calib/estimator_options.hpp"
#include "can/protocol_enums.hpp"
#include "gateway/config/gateway_config.hpp"

namespace cgw::gateway {

template <class E>
struct EnumNames;

// Same names as serial::protocol_name(); a unit test keeps the two equal.
template <>
struct EnumNames<SerialProtocol> {
  static constexpr std::array names{
      std::pair{SerialProtocol::hmr3300, std::string_view{"hmr3300"}},
      std::pair{SerialProtocol::hmr3000, std::string_view{"hmr3000"}},
      std::pair{SerialProtocol::os5000, std::string_view{"os5000"}},
      std::pair{SerialProtocol::nmea, std::string_view{"nmea"}},
  };
};

template <>
struct EnumNames<ProfileKind> {
  static constexpr std::array names{
      std::pair{ProfileKind::native, std::string_view{"native"}},
      std::pair{ProfileKind::nmea2000, std::string_view{"nmea2000"}},
      std::pair{ProfileKind::j1939, std::string_view{"j1939"}},
  };
};

template <>
struct EnumNames<TxMode> {
  static constexpr std::array names{
      std::pair{TxMode::on_sample, std::string_view{"on-sample"}},
      std::pair{TxMode::schedule, std::string_view{"schedule"}},
  };
};

template <>
struct EnumNames<DisturbedHeading> {
  static constexpr std::array names{
      std::pair{DisturbedHeading::not_available, std::string_view{"not-available"}},
      std::pair{DisturbedHeading::measured, std::string_view{"measured"}},
  };
};

template <>
struct EnumNames<PitchRollOrder> {
  static constexpr std::array names{
      std::pair{PitchRollOrder::pitch_roll, std::string_view{"pitch-roll"}},
      std::pair{PitchRollOrder::roll_pitch, std::string_view{"roll-pitch"}},
  };
};

template <>
struct EnumNames<CompensationMethod> {
  static constexpr std::array names{
      std::pair{CompensationMethod::exact, std::string_view{"exact"}},
      std::pair{CompensationMethod::small_angle, std::string_view{"small-angle"}},
  };
};

template <>
struct EnumNames<can::HeadingReference> {
  static constexpr std::array names{
      std::pair{can::HeadingReference::magnetic, std::string_view{"magnetic"}},
      std::pair{can::HeadingReference::true_north, std::string_view{"true"}},
  };
};

// Same names as calib::to_string(Method); a unit test keeps the two equal.
template <>
struct EnumNames<calib::Method> {
  static constexpr std::array names{
      std::pair{calib::Method::plane, std::string_view{"plane"}},
      std::pair{calib::Method::paper, std::string_view{"paper"}},
  };
};

// spdlog's level names.
template <>
struct EnumNames<LogLevel> {
  static constexpr std::array names{
      std::pair{LogLevel::trace, std::string_view{"trace"}},
      std::pair{LogLevel::debug, std::string_view{"debug"}},
      std::pair{LogLevel::info, std::string_view{"info"}},
      std::pair{LogLevel::warn, std::string_view{"warn"}},
      std::pair{LogLevel::error, std::string_view{"error"}},
      std::pair{LogLevel::critical, std::string_view{"critical"}},
      std::pair{LogLevel::off, std::string_view{"off"}},
  };
};

template <class E>
constexpr std::string_view name_of(E value) noexcept {
  for (const auto& [v, name] : EnumNames<E>::names) {
    if (v == value) return name;
  }
  return "?";
}

template <class E>
constexpr std::optional<E> enum_from_name(std::string_view name) noexcept {
  for (const auto& [v, n] : EnumNames<E>::names) {
    if (n == name) return v;
  }
  return std::nullopt;
}

// "a|b|c", for messages and --help.
template <class E>
std::string name_choices() {
  std::string out;
  for (const auto& [v, n] : EnumNames<E>::names) {
    if (!out.empty()) out += '|';
    out += n;
  }
  return out;
}

}  // namespace cgw::gateway
