// Fuzzes the text inputs of the compass simulator (tools/compass-sim): the --motion script parser
// (motion_script.hpp, which reports a bad script as std::invalid_argument only) and the device
// emulators' command handling of lines the host writes, for every protocol.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "gateway/serial/protocol.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/compass-sim/device_emulator.hpp"
#include "tools/compass-sim/motion_script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgw;
  const std::string_view text = fuzz::as_text(data, size);
  try {
    const sim::MotionScript script = sim::MotionScript::parse(text);
    // Durations are checked non-negative, so the script's length is too (possibly infinite).
    CGW_FUZZ_CHECK(script.duration_s() >= 0.0);
    for (const double t : {0.0, script.duration_s() / 2, script.duration_s()})
      (void)script.at(t);
  } catch (const std::invalid_argument&) {
    // A bad script: the simulator prints the message and exits 2.
  }

  for (const serial::Protocol p : {serial::Protocol::hmr3300, serial::Protocol::hmr3000,
                                   serial::Protocol::os5000, serial::Protocol::nmea}) {
    sim::DeviceEmulator device(p, sim::HmrMode::heading, sim::default_sentences(p));
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t end = std::min(text.find_first_of("\r\n", start), text.size());
      (void)device.handle_command(text.substr(start, end - start));
      (void)device.streaming_sentences();
      start = end + 1;
    }
  }
  return 0;
}
