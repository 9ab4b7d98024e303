#include "gateway/serial/protocol.hpp"

#include <array>

namespace cgw::serial {
namespace {

constexpr std::array<std::string_view, 4> kNames{"hmr3300", "hmr3000", "os5000", "nmea"};

}  // namespace

std::optional<Protocol> protocol_from_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<Protocol>(i);
  }
  return std::nullopt;
}

std::string_view protocol_name(Protocol p) noexcept {
  const auto i = static_cast<std::size_t>(p);
  return i < kNames.size() ? kNames[i] : "?";
}

std::string_view protocol_names() noexcept {
  return "hmr3300|hmr3000|os5000|nmea";
}

ParseResult parse_line(const ParserConfig& config, std::string_view line,
                       Clock::time_point arrival) noexcept {
  switch (config.protocol) {
    case Protocol::hmr3300:
      return parse_hmr3300(line, arrival, config.hmr3300);
    case Protocol::os5000:
      return parse_os5000(line, arrival, config.os5000);
    case Protocol::hmr3000: {
      NmeaOptions options = config.nmea;
      options.accept_hmr3000_replies = true;
      return parse_nmea(line, arrival, options);
    }
    case Protocol::nmea: {
      NmeaOptions options = config.nmea;
      options.accept_hmr3000_replies = false;
      return parse_nmea(line, arrival, options);
    }
  }
  return Rejection{RejectReason::unknown_sentence};
}

}  // namespace cgw::serial
