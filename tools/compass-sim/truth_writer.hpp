// compass-sim --truth FILE: one CSV row per line actually sent, with the truth behind it
// (carrier attitude, field in the carrier frame, field in the sensor frame before noise and
// quantisation, the mounting in force and any added field (script remount/disturb), the line).
// Flushed per row, so a killed simulator leaves whole rows.
#pragma once

#include <fstream>
#include <string>
#include <string_view>

#include "tools/compass-sim/sensor_model.hpp"

namespace cgw::sim {

class TruthWriter {
 public:
  explicit TruthWriter(const std::string& path);  // throws std::system_error
  void row(double t_s, std::string_view sentence, const TruthState& truth, std::string_view line);

  static constexpr std::string_view kHeader =
      "t_s,sentence,heading_true_deg,pitch_deg,roll_deg,field_body_x_uT,field_body_y_uT,"
      "field_body_z_uT,field_sensor_x_uT,field_sensor_y_uT,field_sensor_z_uT,alpha_deg,beta_deg,"
      "disturbance_uT,line";

 private:
  std::ofstream out_;
};

}  // namespace cgw::sim
