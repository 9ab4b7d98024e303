#include "gateway/serial/nmea_parser.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <variant>

#include "gateway/serial/nmea_checksum.hpp"
#include "gateway/serial/physical_limits.hpp"
#include "gateway/serial/text_fields.hpp"

namespace cgw::serial {
namespace {

using Fields = std::span<const std::string_view>;

// XDR may carry many transducers; 12 quadruplets is twice what an HMR3000 sends.
constexpr std::size_t kMaxFields = 1 + 4 * 12;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool valid_address(std::string_view a) noexcept {
  if (a.empty()) return false;
  for (char c : a) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) return false;
  }
  return true;
}

CompassSample new_sample(Clock::time_point arrival) noexcept {
  CompassSample s;
  s.arrival = arrival;
  return s;
}

ParseResult finish(const CompassSample& s) noexcept {
  if (only_an_implausible_field(s)) return Rejection{RejectReason::implausible_field};
  if (!has_measurement(s) && s.status == DeviceStatus::none)
    return Rejection{RejectReason::no_value};
  return s;
}

double fold_heading(double deg) noexcept {
  return deg >= kHeadingMaxDeg ? deg - 360.0 : deg;
}

// ---- HDG / HDT / HDM ---------------------------------------------------------------------

// A deviation or variation: a magnitude and E/W, both null when not programmed.
struct SignedAngle {
  std::optional<double> east_deg;
  std::optional<RejectReason> error;
};

SignedAngle east_west(std::string_view value, std::string_view direction) noexcept {
  const FieldValue v = parse_nullable(value, -180.0, 180.0);
  if (v.error) return {std::nullopt, v.error};
  if (!v.value) return {};  // not programmed (some devices still send the E/W letter)
  if (direction == "E") return {*v.value, std::nullopt};
  if (direction == "W") return {-*v.value, std::nullopt};
  return {std::nullopt, RejectReason::not_a_number};
}

ParseResult hdg(Fields f, Clock::time_point arrival) noexcept {
  if (f.size() != 6) return Rejection{RejectReason::wrong_field_count};
  const FieldValue heading = parse_nullable(f[1], 0.0, kHeadingMaxDeg);
  if (heading.error) return Rejection{*heading.error};
  const SignedAngle deviation = east_west(f[2], f[3]);
  if (deviation.error) return Rejection{*deviation.error};
  const SignedAngle variation = east_west(f[4], f[5]);
  if (variation.error) return Rejection{*variation.error};
  CompassSample s = new_sample(arrival);
  if (heading.value) s.heading_sensor_deg = fold_heading(*heading.value);
  s.deviation_east_deg = deviation.east_deg;
  s.variation_east_deg = variation.east_deg;
  return finish(s);
}

ParseResult hdt_hdm(Fields f, Clock::time_point arrival, std::string_view indicator,
                    HeadingReference reference) noexcept {
  if (f.size() != 3) return Rejection{RejectReason::wrong_field_count};
  const FieldValue heading = parse_nullable(f[1], 0.0, kHeadingMaxDeg);
  if (heading.error) return Rejection{*heading.error};
  if (f[2] != indicator && !(f[2].empty() && !heading.value)) {
    return Rejection{RejectReason::unsupported_unit};
  }
  CompassSample s = new_sample(arrival);
  s.heading_reference = reference;
  if (heading.value) s.heading_sensor_deg = fold_heading(*heading.value);
  return finish(s);
}

// ---- XDR ----------------------------------------------------------------------------------

enum class Transducer : std::uint8_t { pitch, roll, mag_x, mag_y, mag_z, other };

// Vendors name the same angles differently: compasses say PITCH (or PTCH) and ROLL, sailing
// instruments (B&G, gpsd's bundg_zeus_9.log) TRIM and HEEL. Heel is roll (starboard down
// positive, as NMEA 0183 HRM's heel angle), trim is pitch (bow up positive). Either spelling
// of one angle counts as that angle: a sentence carrying both is rejected as ambiguous.
Transducer transducer(std::string_view name) noexcept {
  if (iequals(name, "PITCH") || iequals(name, "PTCH") || iequals(name, "TRIM")) {
    return Transducer::pitch;
  }
  if (iequals(name, "ROLL") || iequals(name, "HEEL")) return Transducer::roll;
  if (iequals(name, "MAGX")) return Transducer::mag_x;
  if (iequals(name, "MAGY")) return Transducer::mag_y;
  if (iequals(name, "MAGZ")) return Transducer::mag_z;
  return Transducer::other;
}

ParseResult xdr(Fields f, Clock::time_point arrival, const NmeaOptions& options) noexcept {
  if (f.size() < 5 || (f.size() - 1) % 4 != 0) return Rejection{RejectReason::wrong_field_count};
  CompassSample s = new_sample(arrival);
  std::array<bool, 5> seen{};
  std::array<std::optional<double>, 3> mag;
  for (std::size_t q = 1; q + 3 < f.size(); q += 4) {
    const std::string_view type = f[q];
    const std::string_view value = f[q + 1];
    const std::string_view unit = f[q + 2];
    const Transducer t = transducer(f[q + 3]);
    if (t == Transducer::other) continue;
    const auto index = static_cast<std::size_t>(t);
    if (seen[index]) return Rejection{RejectReason::wrong_field_count};
    seen[index] = true;

    if (t == Transducer::pitch || t == Transducer::roll) {
      if (type != "A") return Rejection{RejectReason::unsupported_unit};
      if (unit != "D" && !(unit.empty() && trim_spaces(value).empty())) {
        return Rejection{RejectReason::unsupported_unit};
      }
      const double limit = t == Transducer::pitch ? kPitchLimitDeg : kRollLimitDeg;
      const FieldValue v = parse_nullable(value, -limit, limit);
      if (v.error) return Rejection{*v.error};
      if (t == Transducer::pitch) {
        s.pitch_sensor_deg = v.value;
        if (!v.value) s.status = s.status | DeviceStatus::pitch_alarm;
      } else {
        s.roll_sensor_deg = v.value;
        if (!v.value) s.status = s.status | DeviceStatus::roll_alarm;
      }
      continue;
    }
    // A magnetometer axis: generic transducer, no unit (the scale is configured).
    if (!unit.empty()) return Rejection{RejectReason::unsupported_unit};
    const double limit = kFieldComponentLimit_uT / options.xdr_field_uT_per_unit;
    const FieldValue v = parse_nullable(value, -limit, limit);
    if (v.error) return Rejection{*v.error};
    if (!v.value) s.status = s.status | DeviceStatus::field_saturated;
    mag[index - static_cast<std::size_t>(Transducer::mag_x)] = v.value;
  }
  if (mag[0] && mag[1] && mag[2]) {
    set_field_if_plausible(
        s, Eigen::Vector3d(*mag[0], *mag[1], *mag[2]) * options.xdr_field_uT_per_unit);
  }
  return finish(s);
}

// ---- HMR3000 proprietary ---------------------------------------------------------------------

double to_degrees(double value, AngleUnit unit) noexcept {
  return unit == AngleUnit::mils ? value * (360.0 / 6400.0) : value;
}

double in_unit(double deg, AngleUnit unit) noexcept {
  return unit == AngleUnit::mils ? deg * (6400.0 / 360.0) : deg;
}

struct StatusLetter {
  bool alarm = false;
  DeviceStatus flags = DeviceStatus::none;
  bool valid = true;
};

// L low alarm, M low warning, N normal, O high warning, P high alarm, C tuning; empty when the
// value is null.
StatusLetter status_letter(std::string_view letter, DeviceStatus alarm_flag,
                           DeviceStatus warning_flag) noexcept {
  if (letter.empty() || letter == "N") return {};
  if (letter == "L" || letter == "P") return {true, alarm_flag, true};
  if (letter == "M" || letter == "O") return {false, warning_flag, true};
  if (letter == "C") return {false, DeviceStatus::calibrating, true};
  return {false, DeviceStatus::none, false};
}

ParseResult ptnthpr(Fields f, Clock::time_point arrival, const NmeaOptions& options) noexcept {
  if (f.size() != 7) return Rejection{RejectReason::wrong_field_count};
  const AngleUnit unit = options.hmr3000_angle_unit;
  struct Slot {
    std::string_view value;
    std::string_view status;
    double low_deg, high_deg;
    DeviceStatus alarm, warning;
    std::optional<double>* out;
  };
  CompassSample s = new_sample(arrival);
  const std::array<Slot, 3> slots{{
      {f[1], f[2], 0.0, kHeadingMaxDeg, DeviceStatus::heading_alarm, DeviceStatus::field_warning,
       &s.heading_sensor_deg},
      {f[3], f[4], -kPitchLimitDeg, kPitchLimitDeg, DeviceStatus::pitch_alarm,
       DeviceStatus::tilt_warning, &s.pitch_sensor_deg},
      {f[5], f[6], -kRollLimitDeg, kRollLimitDeg, DeviceStatus::roll_alarm,
       DeviceStatus::tilt_warning, &s.roll_sensor_deg},
  }};
  for (const Slot& slot : slots) {
    const StatusLetter st = status_letter(slot.status, slot.alarm, slot.warning);
    if (!st.valid) return Rejection{RejectReason::not_a_number};
    const FieldValue v =
        parse_nullable(slot.value, in_unit(slot.low_deg, unit), in_unit(slot.high_deg, unit));
    if (v.error) return Rejection{*v.error};
    s.status = s.status | st.flags;
    if (v.value && !st.alarm) *slot.out = to_degrees(*v.value, unit);
  }
  if (s.heading_sensor_deg) s.heading_sensor_deg = fold_heading(*s.heading_sensor_deg);
  return finish(s);
}

ParseResult ptntccd(Fields f, Clock::time_point arrival, const NmeaOptions& options) noexcept {
  if (f.size() != 8) return Rejection{RejectReason::wrong_field_count};
  // TiltX/Y = 32768 tan(angle): +-90 deg is unbounded, +-89.9 deg is about 2.1e7.
  constexpr double kTiltCountLimit = 1e8;
  const double mag_limit = kFieldComponentLimit_uT / options.ccd_field_uT_per_unit;
  const AngleUnit unit = options.hmr3000_angle_unit;
  std::array<FieldValue, 7> v{
      parse_nullable(f[1], -kTiltCountLimit, kTiltCountLimit),
      parse_nullable(f[2], -kTiltCountLimit, kTiltCountLimit),
      parse_nullable(f[3], -mag_limit, mag_limit),
      parse_nullable(f[4], -mag_limit, mag_limit),
      parse_nullable(f[5], -mag_limit, mag_limit),
      parse_nullable(f[6], 0.0, 2.0 * mag_limit),
      parse_nullable(f[7], 0.0, in_unit(kHeadingMaxDeg, unit)),
  };
  for (const FieldValue& x : v) {
    if (x.error) return Rejection{*x.error};
  }
  CompassSample s = new_sample(arrival);
  if (v[0].value) s.pitch_sensor_deg = std::atan(*v[0].value / 32768.0) * kRadToDeg;
  if (v[1].value) s.roll_sensor_deg = std::atan(*v[1].value / 32768.0) * kRadToDeg;
  if (v[2].value && v[3].value && v[4].value) {
    set_field_if_plausible(
        s, Eigen::Vector3d(*v[2].value, *v[3].value, *v[4].value) * options.ccd_field_uT_per_unit);
  } else if (v[2].value || v[3].value || v[4].value) {
    s.status = s.status | DeviceStatus::field_saturated;
  }
  if (v[6].value) s.heading_sensor_deg = fold_heading(to_degrees(*v[6].value, unit));
  return finish(s);
}

ParseResult hmr3000_reply(std::string_view text, const NmeaOptions& options) noexcept {
  if (!options.accept_hmr3000_replies) return Rejection{RejectReason::unknown_sentence};
  const UnframedSentence u = unframe_sentence(text);
  if (const auto r = checksum_rejection(u.status, options.require_checksum)) {
    return Rejection{*r};
  }
  return DeviceMessage{u.payload == "!0000" ? DeviceMessageKind::command_ack
                                            : DeviceMessageKind::config_reply};
}

// The sentence of address f[0], its fields verified as far as the framing goes.
ParseResult sentence(Fields f, Clock::time_point arrival, const NmeaOptions& options) noexcept {
  const std::string_view address = f[0];
  if (address == "PTNTHPR") return ptnthpr(f, arrival, options);
  if (address == "PTNTCCD") return ptntccd(f, arrival, options);
  if (address == "PTNTRCD") {
    if (f.size() != 11) return Rejection{RejectReason::wrong_field_count};
    return DeviceMessage{DeviceMessageKind::raw_sentence};
  }
  if (address.size() != 5 || address.front() == 'P') {
    return Rejection{RejectReason::unknown_sentence};
  }
  const std::string_view formatter = address.substr(2);
  if (formatter == "HDG") return hdg(f, arrival);
  if (formatter == "HDT") return hdt_hdm(f, arrival, "T", HeadingReference::true_north);
  if (formatter == "HDM") return hdt_hdm(f, arrival, "M", HeadingReference::magnetic);
  if (formatter == "XDR") return xdr(f, arrival, options);
  return Rejection{RejectReason::unknown_sentence};
}

}  // namespace

ParseResult parse_nmea(std::string_view line, Clock::time_point arrival,
                       const NmeaOptions& options) noexcept {
  if (const auto r = screen_line(line)) return Rejection{*r};
  const std::string_view text = trim_spaces(line);
  if (text.front() == '#') return hmr3000_reply(text, options);
  if (text.front() != '$') return Rejection{RejectReason::unknown_sentence};

  const UnframedSentence u = unframe_sentence(text);
  if (const auto r = checksum_rejection(u.status, options.require_checksum)) {
    return Rejection{*r};
  }

  std::array<std::string_view, kMaxFields> storage;
  const auto n = split_fields(u.payload, ',', storage);
  if (!n) return Rejection{RejectReason::wrong_field_count};
  const Fields f(storage.data(), *n);
  if (!valid_address(f[0])) return Rejection{RejectReason::unknown_sentence};

  ParseResult r = sentence(f, arrival, options);
  // Which instrument said it, for a line that several share (heading_source.hpp).
  if (auto* s = std::get_if<CompassSample>(&r)) s->source = SourceId::of(f[0]);
  return r;
}

}  // namespace cgw::serial
