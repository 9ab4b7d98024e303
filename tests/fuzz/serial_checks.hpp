// The promises every serial protocol parser makes about a sample it returns (gateway/serial/
// physical_limits.hpp, compass_sample.hpp): each value is finite and inside its physical range,
// a field never exceeds the magnitude limit, and a sample carries a measurement or a status.
// Also the line variants the serial targets parse besides the line as given.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <variant>

#include <Eigen/Core>

#include "gateway/serial/nmea_checksum.hpp"
#include "gateway/serial/parse_result.hpp"
#include "gateway/serial/physical_limits.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace cgw::fuzz {

inline bool within(const std::optional<double>& v, double low, double high) noexcept {
  return !v || (std::isfinite(*v) && *v >= low && *v <= high);
}

inline bool within(const std::optional<Eigen::Vector3d>& v, double limit) noexcept {
  return !v || (v->allFinite() && v->cwiseAbs().maxCoeff() <= limit);
}

inline void check_parse_result(const serial::ParseResult& r) {
  namespace s = serial;
  const auto* sample = std::get_if<s::CompassSample>(&r);
  if (sample == nullptr) return;
  // [0, 360): the parsers fold 360 to 0.
  CGW_FUZZ_CHECK(within(sample->heading_sensor_deg, 0.0, s::kHeadingMaxDeg));
  CGW_FUZZ_CHECK(!sample->heading_sensor_deg || *sample->heading_sensor_deg < s::kHeadingMaxDeg);
  CGW_FUZZ_CHECK(within(sample->pitch_sensor_deg, -s::kPitchLimitDeg, s::kPitchLimitDeg));
  CGW_FUZZ_CHECK(within(sample->roll_sensor_deg, -s::kRollLimitDeg, s::kRollLimitDeg));
  CGW_FUZZ_CHECK(within(sample->field_sensor_uT, s::kFieldComponentLimit_uT));
  CGW_FUZZ_CHECK(!sample->field_sensor_uT ||
                 sample->field_sensor_uT->norm() <= s::kFieldMagnitudeLimit_uT);
  CGW_FUZZ_CHECK(within(sample->accel_sensor_g, s::kAccelComponentLimit_g));
  CGW_FUZZ_CHECK(within(sample->temperature_degC, s::kTemperatureMinDegC, s::kTemperatureMaxDegC));
  CGW_FUZZ_CHECK(within(sample->deviation_east_deg, -180.0, 180.0));
  CGW_FUZZ_CHECK(within(sample->variation_east_deg, -180.0, 180.0));
  CGW_FUZZ_CHECK(sample->source.view().size() <= s::SourceId::kMaxLength);
  // A line without a usable value is a rejection (no_value / implausible_field), never a sample.
  CGW_FUZZ_CHECK(s::has_measurement(*sample) || sample->status != s::DeviceStatus::none);
  CGW_FUZZ_CHECK(!s::only_an_implausible_field(*sample));
}

// `line` with its NMEA checksum recomputed, when it has the form <lead>payload*hh: a mutated
// sentence then reaches the sentence parsers instead of stopping at bad_checksum.
inline std::optional<std::string> with_valid_checksum(std::string_view line) {
  if (line.empty() || (line.front() != '$' && line.front() != '#')) return std::nullopt;
  const std::size_t star = line.find('*');
  if (star == std::string_view::npos) return std::nullopt;
  const auto hex = serial::checksum_hex(serial::nmea_checksum(line.substr(1, star - 1)));
  std::string out(line.substr(0, star + 1));
  out.append(hex.data(), hex.size());
  return out;
}

}  // namespace cgw::fuzz
