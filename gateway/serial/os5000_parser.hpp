// Parser of the OceanServer OS5000 / OS4000 "$C" tagged format (factory output format 1):
//   $C320.5P0.2R-18.3T19.0*3C
//   $C212.4P2.5R-14.0T28.4Mx107977.90My-79422.00Mz173.27Ax0.045Ay-0.245Az0.977*3A
// Each value is led by its tag (C heading, P pitch, R roll, T temperature degC, D depth,
// Mx/My/Mz field, Ax/Ay/Az acceleration in g; also M and A magnitudes). Parsed by tag, so the
// field selection (`X` command) does not matter; unknown tags (an upper-case letter, then
// lower-case ones) with a numeric value are ignored.
// Checksum as NMEA. Output: sensor frame, degrees, microtesla, g.
// Axes (docs/serial-input.md, "Axis and sign conventions"): Ax/Ay/Az are the specific force on
// the device's x forward, y left, z up axes (Az = +1 g level at rest), so the sample carries
// (Ax, -Ay, -Az); Mx/My/Mz are taken as they come [UNCONFIRMED: no published line with a
// calibrated field confirms their signs]. A field whose magnitude is impossible
// (kFieldMagnitudeLimit_uT; the manual's example under the default scale) is dropped and flagged
// field_implausible; heading, pitch, roll and acceleration stay.
#pragma once

#include <string_view>

#include "gateway/serial/parse_result.hpp"

namespace cgw::serial {

struct Os5000Options {
  bool require_checksum = true;
  // Mx/My/Mz -> microtesla. The values are milligauss only after the user has entered the local
  // horizontal field before a full calibration; otherwise the scale is arbitrary (the manual's
  // example has Mx = 107977.90). Default: milligauss. Only the magnitude is checked.
  double field_uT_per_unit = 0.1;
};

ParseResult parse_os5000(std::string_view line, Clock::time_point arrival,
                         const Os5000Options& options = {}) noexcept;

}  // namespace cgw::serial
