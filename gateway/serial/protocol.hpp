// Protocol selection by name and the one entry point the reader uses to parse a line:
//   hmr3300  Honeywell HMR3300/HMR3200 ASCII (*H heading/pitch/roll, *M counts)
//   hmr3000  the NMEA sentences an HMR3000 sends (HDG, HDT, XDR, PTNTHPR, PTNTCCD, PTNTRCD) plus
//            its '#' configuration replies
//   os5000   OceanServer OS5000 "$C" tagged lines
//   nmea     generic NMEA 0183 compass sentences (HDG, HDT, HDM, XDR; PTNTHPR/PTNTCCD too, as
//            other TrueNorth-style devices send them); '#' lines are unknown sentences
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "gateway/serial/hmr3300_parser.hpp"
#include "gateway/serial/nmea_parser.hpp"
#include "gateway/serial/os5000_parser.hpp"

namespace cgw::serial {

enum class Protocol : std::uint8_t { hmr3300, hmr3000, os5000, nmea };

std::optional<Protocol> protocol_from_name(std::string_view name) noexcept;
std::string_view protocol_name(Protocol p) noexcept;
// "hmr3300|hmr3000|os5000|nmea", for help texts and error messages.
std::string_view protocol_names() noexcept;

struct ParserConfig {
  Protocol protocol = Protocol::hmr3300;
  Hmr3300Options hmr3300;
  NmeaOptions nmea;  // for hmr3000 and nmea
  Os5000Options os5000;
};

ParseResult parse_line(const ParserConfig& config, std::string_view line,
                       Clock::time_point arrival) noexcept;

}  // namespace cgw::serial
