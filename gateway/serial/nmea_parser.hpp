// Parser of NMEA 0183 compass sentences, any talker id (docs/serial-input.md):
//   $--HDG  heading (sensor, i.e. before deviation), deviation, variation
//   $--HDT  true heading           $--HDM  magnetic heading
//   $--XDR  transducer quadruplets; PITCH/PTCH/TRIM, ROLL/HEEL (type A, unit D) and
//           MAGX/MAGY/MAGZ (type G, empty unit: milligauss by default, as the HMR3000 sends
//           them) matched case-insensitively; other transducers (RUDDER, AIRTEMP, ...) are
//           ignored; a null value means saturated
//   $PTNTHPR  HMR3000 heading/pitch/roll with status letters (an alarm, L or P, makes that value
//             unusable; warnings M/O and tuning C become status flags)
//   $PTNTCCD  HMR3000 tilt counts (32768 tan angle), field, heading
// The checksum is verified; a sentence without one is accepted only when configured. Output:
// sensor frame, degrees and microtesla, and the sentence's address as the sample's source. A
// field of impossible magnitude (physical_limits.hpp) is dropped and flagged field_implausible.
#pragma once

#include <cstdint>
#include <string_view>

#include "gateway/serial/parse_result.hpp"

namespace cgw::serial {

// The HMR3000 sends HPR/CCD angles in degrees or mils (an EEPROM setting); 6400 mils = 360 deg.
enum class AngleUnit : std::uint8_t { degrees, mils };

struct NmeaOptions {
  bool require_checksum = true;
  // XDR MAGX/MAGY/MAGZ with an empty unit field -> microtesla. Default: milligauss.
  double xdr_field_uT_per_unit = 0.1;
  // $PTNTCCD MagX/MagY/MagZ ("normalised" counts; scale [UNCONFIRMED]) -> microtesla.
  double ccd_field_uT_per_unit = 0.1;
  AngleUnit hmr3000_angle_unit = AngleUnit::degrees;
  // Recognise the HMR3000's '#' configuration replies ("#!0000*21" ack, "#<value>*hh") as device
  // messages; otherwise they are unknown sentences. Set by the `hmr3000` protocol selection.
  bool accept_hmr3000_replies = false;
};

ParseResult parse_nmea(std::string_view line, Clock::time_point arrival,
                       const NmeaOptions& options = {}) noexcept;

}  // namespace cgw::serial
