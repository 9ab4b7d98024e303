// The NMEA 0183 checksum: 8-bit XOR of every character strictly between the lead character
// ('$', or '#' for HMR3000 configuration commands) and '*', sent as two hex digits, most
// significant first. Used by the NMEA and OS5000 parsers, the HMR3000 command writer and the
// simulator.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "gateway/serial/parse_result.hpp"

namespace cgw::serial {

std::uint8_t nmea_checksum(std::string_view payload) noexcept;

// Two upper-case hex digits.
std::array<char, 2> checksum_hex(std::uint8_t checksum) noexcept;

enum class ChecksumStatus : std::uint8_t {
  valid,
  missing,    // no '*': the sentence has no checksum
  mismatch,   // '*hh' present, wrong value
  malformed,  // '*' not followed by exactly two hex digits
};

struct UnframedSentence {
  std::string_view payload;  // between the lead character and '*' (or the end)
  ChecksumStatus status = ChecksumStatus::missing;
};

// `line` starts with its lead character and has no terminator; trailing spaces are ignored.
UnframedSentence unframe_sentence(std::string_view line) noexcept;

// Why a line with this checksum status is rejected (bad_checksum for a wrong or malformed one,
// missing_checksum for none when one is required), or nothing when it may be parsed.
std::optional<RejectReason> checksum_rejection(ChecksumStatus status,
                                               bool require_checksum) noexcept;

// "<lead><payload>*HH", e.g. nmea_frame('$', "PTNT,HPR") == "$PTNT,HPR*78".
std::string nmea_frame(char lead, std::string_view payload);

}  // namespace cgw::serial
