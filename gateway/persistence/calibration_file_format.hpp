// The calibration file format, version 1 (docs/deployment.md "The calibration file"): a JSON
// document
//
//   { "format": "compass-gateway-calibration", "format_version": 1,
//     "checksum": "crc32:<8 hex digits>", "payload": { ...the calibration... } }
//
// The checksum is the CRC-32 (IEEE 802.3, as zlib) of the payload's canonical text: nlohmann's
// compact dump with sorted keys, ASCII-escaped. CRC-32 because the threat is accidental damage
// (a torn or truncated write, a flipped bit on an SD card): it catches every burst up to 32 bits
// and anything else with probability 1 - 2^-32. A cryptographic hash would add nothing: whoever
// can write the file can recompute any unkeyed hash; the file's permissions are the protection.
//
// Pure functions: bytes in, values out. Decoding never throws and never crashes on any input;
// every problem is a LoadProblem value with a readable detail for the log. The payload stores
// angles in degrees (it is read by people); the record holds radians.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "gateway/calibration/calibration_record.hpp"

namespace cgw::gateway {

inline constexpr std::string_view kCalibrationFormatName = "compass-gateway-calibration";
inline constexpr int kCalibrationFormatVersion = 1;

enum class LoadProblem : std::uint8_t {
  none,                    // loaded
  missing,                 // no file: start uncompensated (normal on a new installation)
  unreadable,              // exists but cannot be read (permissions, I/O error, too large)
  not_json,                // not valid JSON (e.g. truncated)
  not_a_calibration_file,  // JSON, but not our format (no "format" tag, wrong layout)
  unsupported_version,     // another format_version (e.g. written by a newer gateway)
  bad_checksum,            // the payload does not match its checksum (damaged)
  invalid_content,         // checksum fine, but a value is missing or implausible
  other_sensor,            // a valid calibration of another compass (protocol or sensor id)
};

// Stable snake_case name, e.g. "bad_checksum".
std::string_view to_string(LoadProblem p) noexcept;

struct LoadResult {
  std::optional<CalibrationRecord> record;  // set exactly when problem == none
  LoadProblem problem = LoadProblem::missing;
  std::string detail;  // what and where, for the log; empty when loaded

  // A file exists but cannot be used: log it and raise the flag in GatewayHealth.
  bool health_flag() const noexcept {
    return problem != LoadProblem::none && problem != LoadProblem::missing;
  }
};

// The file text of `record` (pretty-printed, trailing newline). committed_at is written as null
// when unset (the store always sets it).
std::string encode_calibration(const CalibrationRecord& record);

// Decodes `bytes`; `expected` is this gateway's sensor identity.
LoadResult decode_calibration(std::string_view bytes, const SensorIdentity& expected) noexcept;

// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init and final XOR 0xFFFFFFFF).
std::uint32_t crc32_ieee(std::string_view bytes) noexcept;

}  // namespace cgw::gateway
