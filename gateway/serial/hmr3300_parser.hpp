// Parser of the Honeywell HMR3300 / HMR3200 ASCII output (no checksum, CR LF, fields separated
// by a comma with or without a space; docs/serial-input.md):
//   *H mode  "123.4, 18.6, -0.5"   heading, pitch, roll in degrees (HMR3200: heading only)
//   *M mode  "1256, -234, -1894"   MagX, MagY, MagZ in signed ADC counts
// The mode is detected per line, as HMRlib does: a line with a '.' is a heading line, an
// all-integer line a magnetometer line. "#I" (invalid command) and the power-on banner are
// device messages, not errors. Output: sensor frame, degrees and microtesla.
#pragma once

#include <cstdint>
#include <string_view>

#include "gateway/serial/parse_result.hpp"

namespace cgw::serial {

// Sources disagree on the order of the two tilt fields (datasheet and HMRlib: pitch, roll; the
// iLab driver: roll, pitch), so it is configurable.
enum class TiltOrder : std::uint8_t { pitch_roll, roll_pitch };

// Counts -> microtesla. The HMR3300's scale is not published [UNCONFIRMED]; the default is the
// documented scale of its 16-bit sibling, the HMR2300: 15 000 counts per gauss (+-2 gauss ->
// +-30 000), i.e. 1/150 uT per count. The misalignment fit is scale-free, so the scale only
// matters for the field magnitude the gateway reports; docs/serial-input.md says how to measure
// it on site.
inline constexpr double kHmr3300DefaultFieldUtPerCount = 100.0 / 15000.0;

struct Hmr3300Options {
  TiltOrder tilt_order = TiltOrder::pitch_roll;
  double field_uT_per_count = kHmr3300DefaultFieldUtPerCount;
};

ParseResult parse_hmr3300(std::string_view line, Clock::time_point arrival,
                          const Hmr3300Options& options = {}) noexcept;

}  // namespace cgw::serial
