#include "gateway/serial/hmr3300_parser.hpp"

#include <array>
#include <cstdlib>
#include <optional>

#include "gateway/serial/physical_limits.hpp"
#include "gateway/serial/text_fields.hpp"

namespace cgw::serial {
namespace {

double fold_heading(double deg) noexcept {
  return deg >= kHeadingMaxDeg ? deg - 360.0 : deg;
}

ParseResult heading_line(std::span<const std::string_view> f, Clock::time_point arrival,
                         const Hmr3300Options& options) noexcept {
  const FieldValue heading = parse_required(f[0], 0.0, kHeadingMaxDeg);
  if (heading.error) return Rejection{*heading.error};
  CompassSample s;
  s.arrival = arrival;
  s.heading_sensor_deg = fold_heading(*heading.value);
  if (f.size() == 1) return s;  // HMR3200

  const bool pitch_first = options.tilt_order == TiltOrder::pitch_roll;
  const FieldValue pitch = parse_required(f[pitch_first ? 1 : 2], -kPitchLimitDeg, kPitchLimitDeg);
  const FieldValue roll = parse_required(f[pitch_first ? 2 : 1], -kRollLimitDeg, kRollLimitDeg);
  // Report the failure of the field that comes first on the line.
  const FieldValue& first = pitch_first ? pitch : roll;
  const FieldValue& second = pitch_first ? roll : pitch;
  if (first.error) return Rejection{*first.error};
  if (second.error) return Rejection{*second.error};
  s.pitch_sensor_deg = *pitch.value;
  s.roll_sensor_deg = *roll.value;
  return s;
}

ParseResult field_line(std::span<const std::string_view> f, Clock::time_point arrival,
                       const Hmr3300Options& options) noexcept {
  Eigen::Vector3d counts;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto c = parse_integer(f[i]);
    if (!c) return Rejection{RejectReason::not_a_number};
    if (std::llabs(*c) > kHmr3300CountLimit) return Rejection{RejectReason::out_of_range};
    counts[static_cast<Eigen::Index>(i)] = static_cast<double>(*c);
  }
  CompassSample s;
  s.arrival = arrival;
  // 32767 counts at the default 1/150 uT are 218 uT per axis: only a configured scale gets here.
  set_field_if_plausible(s, counts * options.field_uT_per_count);
  if (only_an_implausible_field(s)) return Rejection{RejectReason::implausible_field};
  return s;
}

}  // namespace

ParseResult parse_hmr3300(std::string_view line, Clock::time_point arrival,
                          const Hmr3300Options& options) noexcept {
  if (const auto r = screen_line(line)) return Rejection{*r};
  const std::string_view text = trim_spaces(line);

  if (text.front() == '#') {
    return DeviceMessage{text == "#I" ? DeviceMessageKind::invalid_command_reply
                                      : DeviceMessageKind::config_reply};
  }
  // The power-on line is the model number and firmware revision (HMR3400 datasheet; the
  // HMR3300's exact text is [UNCONFIRMED]), so anything starting with the model prefix.
  if (istarts_with(text, "HMR")) return DeviceMessage{DeviceMessageKind::banner};

  std::array<std::string_view, 3> fields;
  const auto n = split_fields(text, ',', fields);
  if (!n || *n == 2) return Rejection{RejectReason::wrong_field_count};
  const std::span<const std::string_view> f(fields.data(), *n);

  const bool has_dot = text.find('.') != std::string_view::npos;
  if (has_dot) return heading_line(f, arrival, options);
  if (*n == 3) return field_line(f, arrival, options);
  // A single field without a decimal point: neither an HMR3200 heading (always 0.1 deg) nor a
  // three-axis line.
  return Rejection{parse_decimal(f[0]) ? RejectReason::wrong_field_count
                                       : RejectReason::not_a_number};
}

}  // namespace cgw::serial
