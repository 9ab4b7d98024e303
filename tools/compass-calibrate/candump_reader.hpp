// Reads a calibration swing from a `candump -L` log of a compass-gateway's bus: every
// CompassFieldRaw frame of the chosen node (sensor-frame field, µT, on the native IDs of
// can/id_scheme.hpp) is one sample, in log order, with the log's timestamp as t (s). Frames of
// other messages, nodes or interfaces are skipped and counted; a CompassFieldRaw with a
// not-available component is no sample. So `candump -L can0 > drive.log` taken while the
// carrier turns is a swing compass-calibrate can estimate, exactly as the gateway would from
// the same samples. The log may be of any network profile: its frames are decoded by compass-ctl's
// profile adapter (tools/compass-ctl/ctl_profile.hpp), so CompassFieldRaw is read from the native
// IDs, NMEA 2000's proprietary PGN 65282 or J1939's Proprietary B 0xFF42 with the same codecs.
#pragma once

#include <cstddef>
#include <istream>
#include <string>
#include <string_view>

#include "can/id_scheme.hpp"
#include "tools/compass-calibrate/csv_reader.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"

namespace cgw::calib::cli {

struct CandumpSwing {
  CsvData data;                  // samples; skipped_rows = unusable CompassFieldRaw frames
  std::size_t lines = 0;         // lines read
  std::size_t other_frames = 0;  // frames of other messages or nodes
  std::size_t unparsable = 0;    // lines that are no candump -L frame
};

CandumpSwing read_candump_swing(std::istream& in, ctl::CtlProfile& profile);
// The native protocol's log.
CandumpSwing read_candump_swing(std::istream& in, const can::IdScheme& ids);

// True when the first line that is neither blank nor a '#' comment looks like candump -L
// ("(seconds.micros) iface ID#DATA"); a CSV header never starts with '('.
bool looks_like_candump_log(std::string_view first_text);

}  // namespace cgw::calib::cli
