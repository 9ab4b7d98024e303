// The JSON object compass-calibrate prints: exactly the keys of docs/calibration.md, in that
// order, angles in degrees. Values that could not be determined are null (a sigma of an
// undetermined plane, hard_iron and deviation B..E without an in-plane iron fit).
#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "calib/calibration_result.hpp"

namespace cgw::calib::cli {

nlohmann::ordered_json result_to_json(const CalibrationResult& r, std::size_t skipped_rows);

}  // namespace cgw::calib::cli
