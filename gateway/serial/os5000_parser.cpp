#include "gateway/serial/os5000_parser.hpp"

#include <array>
#include <optional>

#include "gateway/serial/nmea_checksum.hpp"
#include "gateway/serial/physical_limits.hpp"
#include "gateway/serial/text_fields.hpp"

namespace cgw::serial {
namespace {

enum class Tag : std::uint8_t { C, P, R, T, D, M, Mx, My, Mz, A, Ax, Ay, Az, unknown };
constexpr std::size_t kTagCount = static_cast<std::size_t>(Tag::unknown);

Tag tag_of(std::string_view t) noexcept {
  constexpr std::array<std::string_view, kTagCount> names{"C",  "P",  "R", "T",  "D",  "M", "Mx",
                                                          "My", "Mz", "A", "Ax", "Ay", "Az"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == t) return static_cast<Tag>(i);
  }
  return Tag::unknown;
}

bool is_upper(char c) noexcept {
  return c >= 'A' && c <= 'Z';
}
bool is_lower(char c) noexcept {
  return c >= 'a' && c <= 'z';
}
bool is_number_char(char c) noexcept {
  return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+';
}

// Physical range of each tag's value, in the device's unit (field: unbounded, see header).
struct Range {
  double low, high;
};
Range range_of(Tag t) noexcept {
  constexpr double kUnbounded = 1e12;
  switch (t) {
    case Tag::C:
      return {0.0, kHeadingMaxDeg};
    case Tag::P:
      return {-kPitchLimitDeg, kPitchLimitDeg};
    case Tag::R:
      return {-kRollLimitDeg, kRollLimitDeg};
    case Tag::T:
      return {kTemperatureMinDegC, kTemperatureMaxDegC};
    case Tag::Ax:
    case Tag::Ay:
    case Tag::Az:
      return {-kAccelComponentLimit_g, kAccelComponentLimit_g};
    case Tag::A:
      return {0.0, 2.0 * kAccelComponentLimit_g};
    default:
      return {-kUnbounded, kUnbounded};
  }
}

}  // namespace

ParseResult parse_os5000(std::string_view line, Clock::time_point arrival,
                         const Os5000Options& options) noexcept {
  if (const auto r = screen_line(line)) return Rejection{*r};
  const std::string_view text = trim_spaces(line);
  if (text.front() != '$') return Rejection{RejectReason::unknown_sentence};
  const UnframedSentence u = unframe_sentence(text);
  if (const auto r = checksum_rejection(u.status, options.require_checksum)) {
    return Rejection{*r};
  }
  std::string_view rest = u.payload;
  if (rest.empty() || rest.front() != 'C') return Rejection{RejectReason::unknown_sentence};

  std::array<std::optional<double>, kTagCount> values;
  while (!rest.empty()) {
    // A tag is an upper-case letter and optional lower-case ones (Mx). Anything else here is
    // part of a malformed value, e.g. the exponent of "C1e999".
    if (!is_upper(rest.front())) return Rejection{RejectReason::not_a_number};
    std::size_t t = 1;
    while (t < rest.size() && is_lower(rest[t]))
      ++t;
    std::size_t v = t;
    while (v < rest.size() && is_number_char(rest[v]))
      ++v;
    if (v == t) return Rejection{RejectReason::not_a_number};  // a tag without a value
    const Tag tag = tag_of(rest.substr(0, t));
    const FieldValue value =
        parse_required(rest.substr(t, v - t), range_of(tag).low, range_of(tag).high);
    if (value.error) return Rejection{*value.error};
    rest.remove_prefix(v);
    if (tag == Tag::unknown) continue;
    auto& slot = values[static_cast<std::size_t>(tag)];
    if (slot) return Rejection{RejectReason::wrong_field_count};  // a tag twice
    slot = value.value;
  }
  const auto get = [&](Tag t) { return values[static_cast<std::size_t>(t)]; };

  CompassSample s;
  s.arrival = arrival;
  if (const auto c = get(Tag::C)) s.heading_sensor_deg = *c >= kHeadingMaxDeg ? *c - 360.0 : *c;
  s.pitch_sensor_deg = get(Tag::P);
  s.roll_sensor_deg = get(Tag::R);
  s.temperature_degC = get(Tag::T);
  if (get(Tag::Mx) && get(Tag::My) && get(Tag::Mz)) {
    set_field_if_plausible(s, Eigen::Vector3d(*get(Tag::Mx), *get(Tag::My), *get(Tag::Mz)) *
                                  options.field_uT_per_unit);
  }
  if (get(Tag::Ax) && get(Tag::Ay) && get(Tag::Az)) {
    // The device's Ax/Ay/Az are (sin P, cos P sin R, cos P cos R) of its own P and R at rest:
    // in the manual's line P2.5 R-14.0 comes with Ax 0.045 Ay -0.245 Az 0.977, and those give
    // back pitch 2.56 and roll -14.08 only read this way. That is the specific force on axes
    // x forward, y left, z up; ours (z down, level at rest reads (0, 0, -1 g)) is (Ax, -Ay, -Az).
    s.accel_sensor_g = Eigen::Vector3d(*get(Tag::Ax), -*get(Tag::Ay), -*get(Tag::Az));
  }
  if (only_an_implausible_field(s)) return Rejection{RejectReason::implausible_field};
  if (!has_measurement(s)) return Rejection{RejectReason::no_value};
  return s;
}

}  // namespace cgw::serial
