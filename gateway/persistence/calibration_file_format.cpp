#include "gateway/persistence/calibration_file_format.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <utility>

#include <boost/crc.hpp>
#include <nlohmann/json.hpp>

#include "calib/units.hpp"
#include "gateway/persistence/utc_time_text.hpp"

#ifndef CGW_VERSION
#define CGW_VERSION "unknown"
#endif

namespace cgw::gateway {
namespace {

using calib::deg_to_rad;
using calib::rad_to_deg;
using nlohmann::json;

// Largest angle a record may hold: anything beyond is not a mounting error but damage.
constexpr double kMaxPlausibleAngleDeg = 90.0;

std::string canonical(const json& payload) {
  return payload.dump(-1, ' ', true, json::error_handler_t::replace);
}

std::string checksum_text(std::uint32_t crc) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "crc32:%08x", crc);
  return buf;
}

json iron_to_json(const calib::InPlaneIron& iron) {
  const auto& m = iron.soft_iron_correction;
  return json{
      {"hard_iron_body_xy_uT", {iron.hard_iron_body_xy.x(), iron.hard_iron_body_xy.y()}},
      {"soft_iron_correction", {{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}}},
      {"semi_major_uT", iron.semi_major},
      {"semi_minor_uT", iron.semi_minor},
      {"major_axis_angle_deg", rad_to_deg(iron.major_axis_angle_rad)},
      {"residual_rms_uT", iron.residual_rms},
      {"refinement_iterations", iron.refinement_iterations},
  };
}

json swing_to_json(const SwingGeometry& g) {
  const auto& c = g.circle_centre_sensor_uT;
  return json{
      {"circle_centre_sensor_uT", {c.x(), c.y(), c.z()}},
      {"radius_uT", g.radius_uT},
      {"plane_offset_uT", g.plane_offset_uT},
      {"noise_sigma_uT", g.noise_sigma_uT},
  };
}

// Reads payload fields with a precise complaint for the first bad one.
class Reader {
 public:
  explicit Reader(const json& obj) : obj_(obj) {}

  const std::string& error() const noexcept { return error_; }
  bool ok() const noexcept { return error_.empty(); }

  double number(const char* key, double lo, double hi) {
    const json* v = find(key);
    if (v == nullptr) return 0.0;
    if (!v->is_number()) {
      fail(key, "is not a number");
      return 0.0;
    }
    const double d = v->get<double>();
    if (!std::isfinite(d) || d < lo || d > hi) {
      fail(key, "is out of range");
      return 0.0;
    }
    return d;
  }

  std::uint64_t count(const char* key, std::uint64_t hi) {
    const json* v = find(key);
    if (v == nullptr) return 0;
    if (!v->is_number_unsigned()) {
      fail(key, "is not a non-negative integer");
      return 0;
    }
    const auto n = v->get<std::uint64_t>();
    if (n > hi) {
      fail(key, "is out of range");
      return 0;
    }
    return n;
  }

  std::string text(const char* key) {
    const json* v = find(key);
    if (v == nullptr) return {};
    if (!v->is_string()) {
      fail(key, "is not a string");
      return std::string{};
    }
    return v->get<std::string>();
  }

  const json* find(const char* key) {
    if (!ok()) return nullptr;
    const auto it = obj_.find(key);
    if (it == obj_.end()) {
      fail(key, "is missing");
      return nullptr;
    }
    return &*it;
  }

  void fail(const std::string& key, const char* what) {
    if (ok()) error_ = "\"" + key + "\" " + what;
  }

 private:
  const json& obj_;
  std::string error_;
};

// An array of exactly N finite numbers.
template <int N>
std::optional<Eigen::Matrix<double, N, 1>> finite_vector(const json& v) {
  if (!v.is_array() || v.size() != static_cast<std::size_t>(N)) return std::nullopt;
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const json& x = v[static_cast<std::size_t>(i)];
    if (!x.is_number()) return std::nullopt;
    out[i] = x.get<double>();
    if (!std::isfinite(out[i])) return std::nullopt;
  }
  return out;
}

std::optional<Eigen::Vector2d> vector2(const json& v) {
  return finite_vector<2>(v);
}

std::optional<calib::InPlaneIron> iron_from_json(const json& j, Reader& outer) {
  if (!j.is_object()) {
    outer.fail("in_plane_iron", "is neither null nor an object");
    return std::nullopt;
  }
  Reader r(j);
  calib::InPlaneIron iron;
  if (const json* h = r.find("hard_iron_body_xy_uT")) {
    if (auto v = vector2(*h)) {
      iron.hard_iron_body_xy = *v;
    } else {
      r.fail("hard_iron_body_xy_uT", "is not an array of 2 finite numbers");
    }
  }
  if (const json* m = r.find("soft_iron_correction")) {
    const bool shape = m->is_array() && m->size() == 2;
    const auto row0 = shape ? vector2((*m)[0]) : std::nullopt;
    const auto row1 = shape ? vector2((*m)[1]) : std::nullopt;
    if (row0 && row1) {
      iron.soft_iron_correction << row0->x(), row0->y(), row1->x(), row1->y();
    } else {
      r.fail("soft_iron_correction", "is not a 2x2 array of finite numbers");
    }
  }
  constexpr double kMaxField = 1e6;
  iron.semi_major = r.number("semi_major_uT", 0.0, kMaxField);
  iron.semi_minor = r.number("semi_minor_uT", 0.0, kMaxField);
  iron.major_axis_angle_rad = deg_to_rad(r.number("major_axis_angle_deg", -360.0, 360.0));
  iron.residual_rms = r.number("residual_rms_uT", 0.0, kMaxField);
  iron.refinement_iterations = static_cast<int>(r.count("refinement_iterations", 1000000));
  if (!r.ok()) {
    outer.fail("in_plane_iron", ("has a bad member: " + r.error()).c_str());
    return std::nullopt;
  }
  return iron;
}

std::optional<Eigen::Vector3d> vector3(const json& v) {
  return finite_vector<3>(v);
}

std::optional<SwingGeometry> swing_from_json(const json& j, Reader& outer) {
  if (!j.is_object()) {
    outer.fail("swing", "is neither null nor an object");
    return std::nullopt;
  }
  Reader r(j);
  SwingGeometry g;
  constexpr double kMaxField = 1e6;
  if (const json* c = r.find("circle_centre_sensor_uT")) {
    if (auto v = vector3(*c)) {
      g.circle_centre_sensor_uT = *v;
    } else {
      r.fail("circle_centre_sensor_uT", "is not an array of 3 finite numbers");
    }
  }
  g.radius_uT = r.number("radius_uT", 0.0, kMaxField);
  g.plane_offset_uT = r.number("plane_offset_uT", -kMaxField, kMaxField);
  g.noise_sigma_uT = r.number("noise_sigma_uT", 0.0, kMaxField);
  if (r.ok() && !(g.radius_uT > 0.0)) r.fail("radius_uT", "is not positive");
  if (!r.ok()) {
    outer.fail("swing", ("has a bad member: " + r.error()).c_str());
    return std::nullopt;
  }
  return g;
}

LoadResult problem(LoadProblem p, std::string detail) {
  LoadResult r;
  r.problem = p;
  r.detail = std::move(detail);
  return r;
}

LoadResult decode_payload(const json& payload, const SensorIdentity& expected) {
  Reader r(payload);
  CalibrationRecord rec;
  rec.identity.protocol = r.text("protocol");
  rec.identity.sensor = r.text("sensor");
  if (const json* t = r.find("committed_at")) {
    if (!t->is_null()) {
      const auto parsed = t->is_string() ? parse_utc(t->get<std::string>()) : std::nullopt;
      if (parsed) {
        rec.committed_at = *parsed;
      } else {
        r.fail("committed_at", "is not a UTC time YYYY-MM-DDTHH:MM:SSZ");
      }
    }
  }
  if (r.ok()) {
    const std::string method = r.text("method");
    if (auto m = calib::method_from_string(method)) {
      rec.method = *m;
    } else if (r.ok()) {
      r.fail("method", "is not a known method");
    }
  }
  rec.misalignment.alpha_rad =
      deg_to_rad(r.number("alpha_deg", -kMaxPlausibleAngleDeg, kMaxPlausibleAngleDeg));
  rec.misalignment.beta_rad =
      deg_to_rad(r.number("beta_deg", -kMaxPlausibleAngleDeg, kMaxPlausibleAngleDeg));
  rec.sigma_alpha_rad = deg_to_rad(r.number("sigma_alpha_deg", 0.0, kMaxPlausibleAngleDeg));
  rec.sigma_beta_rad = deg_to_rad(r.number("sigma_beta_deg", 0.0, kMaxPlausibleAngleDeg));
  if (r.ok()) {
    const auto q = calib::quality_from_string(r.text("quality"));
    if (!q || *q == calib::Quality::rejected) {
      r.fail("quality", "is not good or poor");
    } else {
      rec.quality = *q;
    }
  }
  if (const json* reasons = r.find("reasons")) {
    if (!reasons->is_array()) {
      r.fail("reasons", "is not an array");
    } else {
      // Unknown codes (from a newer gateway) are skipped: the list only explains the quality.
      for (const json& code : *reasons) {
        if (!code.is_string()) {
          r.fail("reasons", "holds a non-string");
          break;
        }
        if (auto reason = calib::reason_from_string(code.get<std::string>())) {
          rec.reasons.push_back(*reason);
        }
      }
    }
  }
  rec.samples = static_cast<std::size_t>(r.count("samples", std::uint64_t{1} << 40));
  rec.coverage_deg = r.number("coverage_deg", 0.0, 360.0);
  if (const json* iron = r.find("in_plane_iron"); iron != nullptr && !iron->is_null()) {
    rec.in_plane_iron = iron_from_json(*iron, r);
  }
  // Optional: older files have no "source" (they were all swings).
  if (const auto src = payload.find("source"); src != payload.end()) {
    const auto parsed =
        src->is_string() ? calibration_source_from_string(src->get<std::string>()) : std::nullopt;
    if (parsed) {
      rec.source = *parsed;
    } else {
      r.fail("source", "is not swing or mount_monitor");
    }
  }
  // Optional: files written before the integrity monitors have no "swing" (still version 1:
  // a reader that does not know the key ignores it, one that does reads its absence as unknown).
  if (const auto swing = payload.find("swing"); swing != payload.end() && !swing->is_null()) {
    rec.swing = swing_from_json(*swing, r);
  }
  if (!r.ok()) return problem(LoadProblem::invalid_content, r.error());

  if (rec.identity != expected) {
    return problem(LoadProblem::other_sensor, "made on " + rec.identity.protocol + " sensor \"" +
                                                  rec.identity.sensor + "\", this gateway reads " +
                                                  expected.protocol + " sensor \"" +
                                                  expected.sensor + "\"");
  }
  LoadResult ok;
  ok.problem = LoadProblem::none;
  ok.record = std::move(rec);
  return ok;
}

LoadResult decode(std::string_view bytes, const SensorIdentity& expected) {
  const json doc = json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (doc.is_discarded()) return problem(LoadProblem::not_json, "not valid JSON (truncated?)");
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != kCalibrationFormatName) {
    return problem(LoadProblem::not_a_calibration_file,
                   "no \"format\": \"" + std::string(kCalibrationFormatName) + "\" tag");
  }
  const auto version = doc.find("format_version");
  if (version == doc.end() || !version->is_number_integer()) {
    return problem(LoadProblem::not_a_calibration_file, "no integer \"format_version\"");
  }
  if (*version != kCalibrationFormatVersion) {
    return problem(LoadProblem::unsupported_version, "format_version " + version->dump() +
                                                         ", this gateway reads version " +
                                                         std::to_string(kCalibrationFormatVersion));
  }
  const auto checksum = doc.find("checksum");
  const auto payload = doc.find("payload");
  if (checksum == doc.end() || !checksum->is_string() || payload == doc.end() ||
      !payload->is_object()) {
    return problem(LoadProblem::not_a_calibration_file,
                   "no string \"checksum\" and object \"payload\"");
  }
  const std::string computed = checksum_text(crc32_ieee(canonical(*payload)));
  if (checksum->get<std::string>() != computed) {
    return problem(LoadProblem::bad_checksum, "checksum " + checksum->get<std::string>() +
                                                  " but the payload gives " + computed);
  }
  return decode_payload(*payload, expected);
}

}  // namespace

std::string_view to_string(LoadProblem p) noexcept {
  switch (p) {
    case LoadProblem::none:
      return "none";
    case LoadProblem::missing:
      return "missing";
    case LoadProblem::unreadable:
      return "unreadable";
    case LoadProblem::not_json:
      return "not_json";
    case LoadProblem::not_a_calibration_file:
      return "not_a_calibration_file";
    case LoadProblem::unsupported_version:
      return "unsupported_version";
    case LoadProblem::bad_checksum:
      return "bad_checksum";
    case LoadProblem::invalid_content:
      return "invalid_content";
    case LoadProblem::other_sensor:
      return "other_sensor";
  }
  return "?";
}

std::uint32_t crc32_ieee(std::string_view bytes) noexcept {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

std::string encode_calibration(const CalibrationRecord& rec) {
  json reasons = json::array();
  for (calib::Reason r : rec.reasons)
    reasons.push_back(std::string(calib::to_string(r)));
  json payload{
      {"protocol", rec.identity.protocol},
      {"sensor", rec.identity.sensor},
      {"committed_at", rec.committed_at ? json(format_utc(*rec.committed_at)) : json(nullptr)},
      {"method", std::string(calib::to_string(rec.method))},
      {"alpha_deg", rad_to_deg(rec.misalignment.alpha_rad)},
      {"beta_deg", rad_to_deg(rec.misalignment.beta_rad)},
      {"sigma_alpha_deg", rad_to_deg(rec.sigma_alpha_rad)},
      {"sigma_beta_deg", rad_to_deg(rec.sigma_beta_rad)},
      {"quality", std::string(calib::to_string(rec.quality))},
      {"reasons", std::move(reasons)},
      {"samples", static_cast<std::uint64_t>(rec.samples)},
      {"coverage_deg", rec.coverage_deg},
      {"in_plane_iron", rec.in_plane_iron ? iron_to_json(*rec.in_plane_iron) : json(nullptr)},
      {"swing", rec.swing ? swing_to_json(*rec.swing) : json(nullptr)},
      {"source", std::string(to_string(rec.source))},
      {"written_by", std::string("compass-gateway ") + CGW_VERSION},
  };
  nlohmann::ordered_json doc;
  doc["format"] = kCalibrationFormatName;
  doc["format_version"] = kCalibrationFormatVersion;
  doc["checksum"] = checksum_text(crc32_ieee(canonical(payload)));
  doc["payload"] = nlohmann::ordered_json::parse(canonical(payload));
  return doc.dump(2, ' ', true, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

LoadResult decode_calibration(std::string_view bytes, const SensorIdentity& expected) noexcept {
  try {
    return decode(bytes, expected);
  } catch (const std::exception& e) {
    // nlohmann's typed accessors above are all guarded; this is a last line of defence so that
    // no byte sequence can take the daemon down.
    return problem(LoadProblem::invalid_content, std::string("unexpected content: ") + e.what());
  }
}

}  // namespace cgw::gateway
