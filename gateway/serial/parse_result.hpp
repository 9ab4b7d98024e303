// What a protocol parser makes of one received line (gateway/serial/*_parser.hpp): a sample
// (sensor frame; degrees, microtesla, g), a typed rejection saying why the line is unusable, or
// a device message that is expected traffic but carries no measurement (a power-on banner, a
// command reply). Device messages are never counted as errors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <variant>

#include "gateway/serial/compass_sample.hpp"

namespace cgw::serial {

enum class RejectReason : std::uint8_t {
  empty,              // nothing but spaces
  too_long,           // over the line-length cap (framer) or the parsers' absolute limit
  non_printable,      // a byte outside printable ASCII (0x20..0x7E): binary, NUL, UTF-8, DEL
  bad_checksum,       // NMEA/OS5000 checksum present but wrong or malformed
  missing_checksum,   // no '*hh' and the configuration requires one
  wrong_field_count,  // not the number of fields the sentence or line form needs
  not_a_number,       // a field that must be a decimal number (or a status letter) is not
  out_of_range,       // a number outside its physical range (heading, tilt, counts, field)
  unsupported_unit,   // an NMEA unit field we do not convert (XDR angle not in degrees, ...)
  unknown_sentence,   // an NMEA sentence or proprietary tag this parser does not handle
  no_value,           // well formed, but every value is null and no status is reported
  // The line's only value is a field beyond kFieldMagnitudeLimit_uT (a wrong scale, usually).
  // A line with other values keeps them: the field alone is dropped (field_implausible).
  implausible_field,
  // A heading sentence from another source than the one the reader locked onto on a line that
  // carries several (gateway/serial/heading_source.hpp); assigned by the reader, not a parser.
  other_heading_source,
};
inline constexpr std::size_t kRejectReasonCount = 13;

std::string_view to_string(RejectReason r) noexcept;

struct Rejection {
  RejectReason reason = RejectReason::empty;
  friend bool operator==(const Rejection&, const Rejection&) = default;
};

enum class DeviceMessageKind : std::uint8_t {
  banner,                 // HMR3x00 power-on model/firmware line
  invalid_command_reply,  // HMR3x00 "#I"
  command_ack,            // HMR3000 "#!0000*21"
  config_reply,           // HMR3000 "#<value>*hh" answer to a query, other '#' replies
  raw_sentence,           // a known sentence we deliberately do not use (HMR3000 $PTNTRCD)
};

std::string_view to_string(DeviceMessageKind k) noexcept;

struct DeviceMessage {
  DeviceMessageKind kind = DeviceMessageKind::banner;
  friend bool operator==(const DeviceMessage&, const DeviceMessage&) = default;
};

using ParseResult = std::variant<CompassSample, Rejection, DeviceMessage>;

}  // namespace cgw::serial
