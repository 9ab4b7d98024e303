// Fuzzes the NMEA 0183 parser through the reader's dispatch (gateway/serial/protocol.hpp) as both
// protocols using it, hmr3000 (angles in degrees or mils) and nmea, checksum required or not, and
// with the checksum recomputed so that mutated sentences reach the sentence parsers.
#include <cstddef>
#include <cstdint>

#include "gateway/serial/protocol.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/serial_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgw::serial;
  const std::string_view line = cgw::fuzz::as_text(data, size);
  const auto repaired = cgw::fuzz::with_valid_checksum(line);
  const auto parse = [&](const ParserConfig& config) {
    cgw::fuzz::check_parse_result(parse_line(config, line, Clock::time_point{}));
    if (repaired) cgw::fuzz::check_parse_result(parse_line(config, *repaired, Clock::time_point{}));
  };
  for (const bool require_checksum : {true, false}) {
    ParserConfig config;
    config.nmea.require_checksum = require_checksum;
    config.protocol = Protocol::nmea;
    parse(config);
    config.protocol = Protocol::hmr3000;
    for (const AngleUnit unit : {AngleUnit::degrees, AngleUnit::mils}) {
      config.nmea.hmr3000_angle_unit = unit;
      parse(config);
    }
  }
  return 0;
}
