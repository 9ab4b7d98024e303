#include "tools/compass-calibrate/result_json.hpp"

#include <cmath>

#include "calib/units.hpp"

namespace cgw::calib::cli {

namespace {

nlohmann::ordered_json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json optional_number(const std::optional<double>& x) {
  return x ? number_or_null(*x) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json result_to_json(const CalibrationResult& r, std::size_t skipped_rows) {
  nlohmann::ordered_json j;
  j["method"] = std::string(to_string(r.method));
  j["alpha_deg"] = number_or_null(rad_to_deg(r.misalignment.alpha_rad));
  j["beta_deg"] = number_or_null(rad_to_deg(r.misalignment.beta_rad));
  j["sigma_alpha_deg"] = number_or_null(rad_to_deg(r.sigma_alpha_rad));
  j["sigma_beta_deg"] = number_or_null(rad_to_deg(r.sigma_beta_rad));
  j["samples"] = r.samples;
  j["skipped_rows"] = skipped_rows;
  j["coverage_deg"] = number_or_null(r.coverage_deg);
  j["largest_gap_deg"] = number_or_null(r.largest_gap_deg);
  j["radius"] = number_or_null(r.radius);
  j["plane_offset"] = number_or_null(r.plane_offset);
  j["residual_rms"] = number_or_null(r.residual_rms);
  j["quality"] = std::string(to_string(r.quality));
  auto reasons = nlohmann::ordered_json::array();
  for (Reason x : r.reasons)
    reasons.push_back(std::string(to_string(x)));
  j["reasons"] = reasons;
  j["normal"] = {number_or_null(r.normal.x()), number_or_null(r.normal.y()),
                 number_or_null(r.normal.z())};
  auto iterations = nlohmann::ordered_json::array();
  for (const IterationStep& s : r.iterations) {
    nlohmann::ordered_json step;
    step["alpha_deg"] = number_or_null(rad_to_deg(s.alpha_rad));
    step["beta_deg"] = number_or_null(rad_to_deg(s.beta_rad));
    iterations.push_back(step);
  }
  j["iterations"] = iterations;
  if (r.in_plane_iron) {
    // In-plane only: along the normal, hard iron cannot be told from the vertical field.
    const Eigen::Vector3d body(r.in_plane_iron->hard_iron_body_xy.x(),
                               r.in_plane_iron->hard_iron_body_xy.y(), 0.0);
    const Eigen::Vector3d sensor = to_sensor_frame(r.misalignment, body);
    j["hard_iron"] = {sensor.x(), sensor.y(), sensor.z()};
  } else {
    j["hard_iron"] = nullptr;
  }
  nlohmann::ordered_json dev;
  if (r.deviation) {
    dev["A"] = optional_number(r.deviation->a_deg);
    dev["B"] = number_or_null(r.deviation->b_deg);
    dev["C"] = number_or_null(r.deviation->c_deg);
    dev["D"] = number_or_null(r.deviation->d_deg);
    dev["E"] = number_or_null(r.deviation->e_deg);
  } else {
    for (const char* k : {"A", "B", "C", "D", "E"})
      dev[k] = nullptr;
  }
  j["deviation_deg"] = dev;
  if (r.accel_check) {
    nlohmann::ordered_json a;
    a["alpha_deg"] = rad_to_deg(r.accel_check->misalignment.alpha_rad);
    a["beta_deg"] = rad_to_deg(r.accel_check->misalignment.beta_rad);
    a["delta_alpha_deg"] = rad_to_deg(r.accel_check->delta_alpha_rad);
    a["delta_beta_deg"] = rad_to_deg(r.accel_check->delta_beta_rad);
    a["angle_deg"] = rad_to_deg(r.accel_check->angle_between_rad);
    a["samples"] = r.accel_check->samples;
    j["accel_check_deg"] = a;
  } else {
    j["accel_check_deg"] = nullptr;
  }
  return j;
}

}  // namespace cgw::calib::cli
