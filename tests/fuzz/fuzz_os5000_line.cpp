// Fuzzes the OceanServer OS5000 "$C" line parser through the reader's protocol dispatch
// (gateway/serial/protocol.hpp parse_line, protocol os5000), checksum required or not, and with
// the line's checksum recomputed so that mutated tag lists reach the tag parser.
#include <cstddef>
#include <cstdint>

#include "gateway/serial/protocol.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/serial_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgw::serial;
  const std::string_view line = cgw::fuzz::as_text(data, size);
  const auto repaired = cgw::fuzz::with_valid_checksum(line);
  for (const bool require_checksum : {true, false}) {
    ParserConfig config;
    config.protocol = Protocol::os5000;
    config.os5000.require_checksum = require_checksum;
    cgw::fuzz::check_parse_result(parse_line(config, line, Clock::time_point{}));
    if (repaired) cgw::fuzz::check_parse_result(parse_line(config, *repaired, Clock::time_point{}));
  }
  return 0;
}
