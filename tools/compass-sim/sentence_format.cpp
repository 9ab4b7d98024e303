#include "tools/compass-sim/sentence_format.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "gateway/serial/nmea_checksum.hpp"

namespace cgw::sim {
namespace {

constexpr std::array<std::string_view, 9> kNames{"hmr_heading", "hmr_field", "hpr", "hdg",   "hdt",
                                                 "hdm",         "xdr",       "ccd", "os5000"};
constexpr double kDeg = std::numbers::pi / 180.0;

std::string counts(double value_uT, double uT_per_count) {
  return std::to_string(std::llround(value_uT / uT_per_count));
}

std::string milligauss(double uT) {
  return fixed(uT * 10.0, 1);
}

std::string nmea(std::string_view payload) {
  return serial::nmea_frame('$', payload);
}

std::string hpr(const DeviceReading& r, const FormatOptions& o) {
  const double total = r.field_sensor_uT.norm();
  const bool field_alarm = total < o.field_alarm_low_uT || total > o.field_alarm_high_uT;
  const char field_status = total < o.field_alarm_low_uT    ? 'L'
                            : total > o.field_alarm_high_uT ? 'P'
                                                            : 'N';
  const auto tilt = [&](double deg, std::string& out) {
    const bool alarm = std::abs(deg) > o.tilt_alarm_deg;
    out += alarm ? "" : fixed(deg, 1);
    out += ',';
    out += alarm ? (deg < 0 ? 'L' : 'P') : 'N';
  };
  std::string p = "PTNTHPR,";
  p += field_alarm ? "" : fixed(heading_tenths(r.heading_magnetic_deg), 1);
  p += ',';
  p += field_status;
  p += ',';
  tilt(r.pitch_deg, p);
  p += ',';
  tilt(r.roll_deg, p);
  return nmea(p);
}

}  // namespace

std::string_view to_string(Sentence s) noexcept {
  return kNames[static_cast<std::size_t>(s)];
}

std::optional<Sentence> sentence_from_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<Sentence>(i);
  }
  return std::nullopt;
}

std::string fixed(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double rounded = std::round(value * scale) / scale;
  if (rounded == 0.0) rounded = 0.0;  // drops the sign of -0
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", decimals, rounded);
  return buf.data();
}

double heading_tenths(double deg) {
  const double h = std::round(deg * 10.0) / 10.0;
  return h >= 360.0 ? h - 360.0 : h;
}

std::string format_sentence(Sentence s, const DeviceReading& r, const FormatOptions& o) {
  const Eigen::Vector3d& b = r.field_sensor_uT;
  const double heading = heading_tenths(r.heading_magnetic_deg);
  switch (s) {
    case Sentence::hmr_heading: {
      const bool pitch_first = o.tilt_order == serial::TiltOrder::pitch_roll;
      return fixed(heading, 1) + ", " + fixed(pitch_first ? r.pitch_deg : r.roll_deg, 1) + ", " +
             fixed(pitch_first ? r.roll_deg : r.pitch_deg, 1);
    }
    case Sentence::hmr_field:
      return counts(b.x(), o.hmr_field_uT_per_count) + ", " +
             counts(b.y(), o.hmr_field_uT_per_count) + ", " +
             counts(b.z(), o.hmr_field_uT_per_count);
    case Sentence::hpr:
      return hpr(r, o);
    case Sentence::hdg: {
      std::string p = o.talker + "HDG," + fixed(heading, 1) + ",0.0,E,";
      if (o.variation_deg) {
        p += fixed(std::abs(*o.variation_deg), 1) + (*o.variation_deg < 0 ? ",W" : ",E");
      } else {
        p += ",";
      }
      return nmea(p);
    }
    case Sentence::hdt: {
      std::string p = o.talker + "HDT,";
      if (o.variation_deg)
        p += fixed(heading_tenths(std::fmod(heading + *o.variation_deg + 360.0, 360.0)), 1);
      return nmea(p + ",T");
    }
    case Sentence::hdm:
      return nmea(o.talker + "HDM," + fixed(heading, 1) + ",M");
    case Sentence::xdr:
      return nmea(o.talker + "XDR,A," + fixed(r.pitch_deg, 1) + ",D,PITCH,A," +
                  fixed(r.roll_deg, 1) + ",D,ROLL,G," + milligauss(b.x()) + ",,MAGX,G," +
                  milligauss(b.y()) + ",,MAGY,G," + milligauss(b.z()) + ",,MAGZ,G," +
                  milligauss(b.norm()) + ",,MAGT");
    case Sentence::ccd: {
      const auto tilt_counts = [](double deg) {
        return std::to_string(std::llround(32768.0 * std::tan(deg * kDeg)));
      };
      const auto mg = [](double uT) { return std::to_string(std::llround(uT * 10.0)); };
      return nmea("PTNTCCD," + tilt_counts(r.pitch_deg) + "," + tilt_counts(r.roll_deg) + "," +
                  mg(b.x()) + "," + mg(b.y()) + "," + mg(b.z()) + "," + mg(b.norm()) + "," +
                  fixed(heading, 1));
    }
    case Sentence::os5000: {
      // The device's axes are x forward, y left, z up (gateway/serial/os5000_parser.cpp): ours
      // (z down) with y and z negated, so that a level device says Az +1 g as the real one does.
      const Eigen::Vector3d a(r.accel_sensor_g.x(), -r.accel_sensor_g.y(), -r.accel_sensor_g.z());
      return nmea("C" + fixed(heading, 1) + "P" + fixed(r.pitch_deg, 1) + "R" +
                  fixed(r.roll_deg, 1) + "T" + fixed(o.temperature_degC, 1) + "Mx" +
                  fixed(b.x() * 10.0, 2) + "My" + fixed(b.y() * 10.0, 2) + "Mz" +
                  fixed(b.z() * 10.0, 2) + "Ax" + fixed(a.x(), 3) + "Ay" + fixed(a.y(), 3) + "Az" +
                  fixed(a.z(), 3));
    }
  }
  return {};
}

}  // namespace cgw::sim
