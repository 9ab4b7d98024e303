// The lines compass-sim sends, quantised like the real devices: 0.1 deg angles, integer HMR3300
// counts, milligauss with one decimal in HMR3000 XDR, OS5000 "$C" fields with their manual's
// decimals. NMEA and OS5000 lines carry a valid checksum (faults corrupt it later). No line end.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "gateway/serial/hmr3300_parser.hpp"
#include "tools/compass-sim/sensor_model.hpp"

namespace cgw::sim {

enum class Sentence : std::uint8_t {
  hmr_heading,  // HMR3300 *H "123.4, 18.6, -0.5"
  hmr_field,    // HMR3300 *M "1256, -234, -1894"
  hpr,          // $PTNTHPR
  hdg,          // $--HDG
  hdt,          // $--HDT
  hdm,          // $--HDM
  xdr,          // $--XDR pitch, roll, MAGX/Y/Z (milligauss)
  ccd,          // $PTNTCCD
  os5000,       // $C...
};

std::string_view to_string(Sentence s) noexcept;
std::optional<Sentence> sentence_from_name(std::string_view name) noexcept;

struct FormatOptions {
  serial::TiltOrder tilt_order = serial::TiltOrder::pitch_roll;
  double hmr_field_uT_per_count = serial::kHmr3300DefaultFieldUtPerCount;
  std::string talker = "HC";
  // The variation programmed into the device (east positive): HDG carries it, HDT needs it.
  std::optional<double> variation_deg;
  // HMR3000 HPR status: |field| outside [low, high] uT is an alarm (value null); |tilt| beyond
  // the limit is a tilt alarm.
  double field_alarm_low_uT = 0.0;
  double field_alarm_high_uT = 1e9;
  double tilt_alarm_deg = 60.0;
  double temperature_degC = 20.0;  // OS5000 T field
};

std::string format_sentence(Sentence s, const DeviceReading& r, const FormatOptions& options);

// Text of a number with `decimals` digits, never "-0.0".
std::string fixed(double value, int decimals);
// Heading rounded to 0.1 deg and folded into [0, 360).
double heading_tenths(double deg);

}  // namespace cgw::sim
