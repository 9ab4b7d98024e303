#include "tools/compass-sim/truth_writer.hpp"

#include <array>
#include <cerrno>
#include <cstdio>
#include <system_error>

namespace cgw::sim {

TruthWriter::TruthWriter(const std::string& path) : out_(path, std::ios::trunc) {
  if (!out_) throw std::system_error(errno, std::system_category(), "--truth " + path);
  out_ << kHeader << '\n' << std::flush;
}

void TruthWriter::row(double t_s, std::string_view sentence, const TruthState& t,
                      std::string_view line) {
  std::array<char, 512> buf{};
  std::snprintf(buf.data(), buf.size(),
                "%.4f,%.*s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,", t_s,
                static_cast<int>(sentence.size()), sentence.data(), t.heading_true_deg, t.pitch_deg,
                t.roll_deg, t.field_body_uT.x(), t.field_body_uT.y(), t.field_body_uT.z(),
                t.field_sensor_uT.x(), t.field_sensor_uT.y(), t.field_sensor_uT.z(), t.alpha_deg,
                t.beta_deg, t.disturbance_uT);
  out_ << buf.data() << '"';
  for (char c : line) {
    if (c == '"') out_ << '"';
    out_ << c;
  }
  out_ << "\"\n" << std::flush;
}

}  // namespace cgw::sim
