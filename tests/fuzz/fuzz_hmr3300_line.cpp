// Fuzzes the Honeywell HMR3300/HMR3200 line parser through the reader's protocol dispatch
// (gateway/serial/protocol.hpp parse_line, protocol hmr3300), with both tilt-field orders.
#include <cstddef>
#include <cstdint>

#include "gateway/serial/protocol.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/serial_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgw::serial;
  const std::string_view line = cgw::fuzz::as_text(data, size);
  for (const TiltOrder order : {TiltOrder::pitch_roll, TiltOrder::roll_pitch}) {
    ParserConfig config;
    config.protocol = Protocol::hmr3300;
    config.hmr3300.tilt_order = order;
    cgw::fuzz::check_parse_result(parse_line(config, line, Clock::time_point{}));
  }
  return 0;
}
