#include "tools/compass-sim/sim_cli.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace cgw::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Dropout parse_dropout(const std::string& text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) throw CLI::ValidationError("--dropout", "want START:DURATION");
  try {
    return {std::stod(text.substr(0, colon)), std::stod(text.substr(colon + 1))};
  } catch (const std::exception&) {
    throw CLI::ValidationError("--dropout", "want START:DURATION, got " + text);
  }
}

}  // namespace

std::optional<SimConfig> parse_sim_cli(int argc, char** argv, int& exit_code) {
  SimConfig c;
  CLI::App app{
      "compass-sim: a simulated serial compass on a pseudo-terminal. Prints the pty slave path as "
      "its first stdout line (and the new path after each simulated disconnect), then streams "
      "until killed or --duration. Times are simulated seconds (see --time-scale)."};

  std::string protocol = "hmr3300";
  app.add_option("--protocol", protocol, "hmr3300|hmr3000|os5000|nmea")
      ->check(CLI::IsMember({"hmr3300", "hmr3000", "os5000", "nmea"}))
      ->capture_default_str();
  app.add_option("--rate", c.rate_hz, "Output epochs per simulated second")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  app.add_option("--seed", c.seed, "Seed of the noise and fault streams")->capture_default_str();
  app.add_option("--link", c.link, "Keep a symlink PATH -> the current pty slave");
  app.add_option("--truth", c.truth_path, "Write a CSV of the truth behind every line sent");
  app.add_option("--duration", c.duration_s, "Stop after S simulated seconds (default: never)")
      ->check(CLI::PositiveNumber);
  app.add_option("--time-scale", c.time_scale, "Simulated seconds per wall second")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  app.add_flag("--start-on-open", c.start_on_open,
               "Start simulated time when a reader first opens the pty");

  app.add_option("--script", c.script,
                 "Motion: 'hold H D; rotate A D; wait D; tilt P R' (degrees, seconds)")
      ->capture_default_str();
  app.add_option("--heading", c.initial.rotation_deg, "Initial heading (rotation), degrees");
  app.add_option("--plane-pitch", c.initial.plane_pitch_deg, "Tilt of the rotation plane, deg")
      ->check(CLI::Range(-89.0, 89.0));
  app.add_option("--plane-roll", c.initial.plane_roll_deg, "Tilt of the rotation plane, deg")
      ->check(CLI::Range(-180.0, 180.0));

  double intensity_uT = 50.0, inclination_deg = 60.0;
  std::optional<double> horizontal_uT, vertical_uT;
  auto* f_opt = app.add_option("--field-intensity", intensity_uT, "Total field F, uT")
                    ->check(CLI::PositiveNumber)
                    ->capture_default_str();
  auto* i_opt = app.add_option("--inclination", inclination_deg, "Inclination (dip), degrees")
                    ->check(CLI::Range(-90.0, 90.0))
                    ->capture_default_str();
  auto* h_opt =
      app.add_option("--horizontal", horizontal_uT, "Horizontal field H, uT (with --vertical)");
  auto* v_opt =
      app.add_option("--vertical", vertical_uT, "Vertical field V (down), uT (with --horizontal)");
  h_opt->needs(v_opt)->excludes(f_opt)->excludes(i_opt);
  v_opt->needs(h_opt);
  app.add_option("--declination", c.field.declination_deg, "Declination, degrees east");
  std::optional<double> variation;
  app.add_option("--variation", variation,
                 "Variation programmed in the device, degrees east (HDG carries it, HDT needs it)");

  double alpha_deg = 0.0, beta_deg = 0.0, yaw_deg = 0.0;
  app.add_option("--alpha", alpha_deg, "Misalignment about body y, degrees")->capture_default_str();
  app.add_option("--beta", beta_deg, "Misalignment about body x, degrees")->capture_default_str();
  app.add_option("--yaw-offset", yaw_deg, "Mounting yaw offset, degrees")->capture_default_str();
  std::vector<double> hard_iron, soft_iron;
  app.add_option("--hard-iron", hard_iron, "Hard iron X,Y,Z in the sensor frame, uT")
      ->delimiter(',')
      ->expected(3);
  app.add_option("--soft-iron", soft_iron, "Soft-iron matrix, 9 values row-major")
      ->delimiter(',')
      ->expected(9);
  app.add_option("--noise-uT", c.errors.field_noise_uT, "Field white noise, 1 sigma per axis, uT")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--noise-deg", c.errors.angle_noise_deg, "Pitch/roll white noise, 1 sigma, deg")
      ->check(CLI::NonNegativeNumber);

  std::string mode = "H";
  app.add_option("--mode", mode,
                 "HMR3300 start mode (stored in its NVM): H heading, M magnetometer")
      ->check(CLI::IsMember({"H", "M"}))
      ->capture_default_str();
  std::string tilt_order = "pitch-roll";
  app.add_option("--tilt-order", tilt_order, "HMR3300 *H field order")
      ->check(CLI::IsMember({"pitch-roll", "roll-pitch"}))
      ->capture_default_str();
  app.add_option("--uT-per-count", c.format.hmr_field_uT_per_count, "HMR3300 *M scale")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("!--no-banner", c.banner, "HMR3300: no power-on banner line");
  app.add_option("--talker", c.format.talker, "NMEA talker id")->capture_default_str();
  std::vector<std::string> sentences;
  app.add_option("--sentences", sentences, "hmr3000/nmea sentences: hpr,hdg,hdt,hdm,xdr,ccd")
      ->delimiter(',');
  std::vector<double> field_alarm;
  app.add_option("--field-alarm", field_alarm, "HMR3000 HPR field alarm LOW,HIGH (|B|, uT)")
      ->delimiter(',')
      ->expected(2);
  app.add_option("--tilt-alarm", c.format.tilt_alarm_deg, "HMR3000 HPR tilt alarm, degrees")
      ->capture_default_str();
  app.add_option("--temperature", c.format.temperature_degC, "OS5000 temperature, degC")
      ->capture_default_str();

  app.add_option("--garbage-rate", c.faults.garbage_bytes_per_s, "Random bytes per second")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bad-checksum-prob", c.faults.bad_checksum_probability,
                 "Probability that a line's checksum is wrong")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--drop-prob", c.faults.drop_probability, "Probability that a line is not sent")
      ->check(CLI::Range(0.0, 1.0));
  std::vector<std::string> dropouts;
  app.add_option("--dropout", dropouts, "START:DURATION of silence (repeatable)");
  app.add_option("--disconnect-after", c.disconnect_after_s,
                 "Close the pty at T s and recreate it after --disconnect-pause (repeatable)");
  app.add_option("--disconnect-pause", c.disconnect_pause_s, "Seconds without a pty")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--verbose", c.verbose, "Log every line sent on stderr");

  try {
    app.parse(argc, argv);
    c.protocol = *serial::protocol_from_name(protocol);
    if (horizontal_uT) {
      c.field.horizontal_uT = *horizontal_uT;
      c.field.vertical_uT = *vertical_uT;
    } else {
      c.field.horizontal_uT = intensity_uT * std::cos(inclination_deg * kDeg);
      c.field.vertical_uT = intensity_uT * std::sin(inclination_deg * kDeg);
    }
    c.format.variation_deg = variation;
    c.mounting.tilt = {alpha_deg * kDeg, beta_deg * kDeg};
    c.mounting.yaw_offset_rad = yaw_deg * kDeg;
    if (!hard_iron.empty())
      c.errors.hard_iron_uT = Eigen::Vector3d(hard_iron[0], hard_iron[1], hard_iron[2]);
    if (!soft_iron.empty()) {
      for (int i = 0; i < 9; ++i)
        c.errors.soft_iron(i / 3, i % 3) = soft_iron[static_cast<std::size_t>(i)];
    }
    c.hmr_mode = mode == "M" ? HmrMode::magnetometer : HmrMode::heading;
    c.format.tilt_order =
        tilt_order == "roll-pitch" ? serial::TiltOrder::roll_pitch : serial::TiltOrder::pitch_roll;
    for (const std::string& name : sentences) {
      const auto s = sentence_from_name(name);
      if (!s || *s == Sentence::hmr_heading || *s == Sentence::hmr_field ||
          *s == Sentence::os5000) {
        throw CLI::ValidationError("--sentences", "unknown sentence " + name);
      }
      c.sentences.push_back(*s);
    }
    if (!field_alarm.empty()) {
      c.format.field_alarm_low_uT = field_alarm[0];
      c.format.field_alarm_high_uT = field_alarm[1];
    }
    for (const std::string& d : dropouts)
      c.faults.dropouts.push_back(parse_dropout(d));
    (void)MotionScript::parse(c.script, c.initial);  // fail now, with the parser's message
  } catch (const CLI::ParseError& e) {
    exit_code = app.exit(e);
    return std::nullopt;
  } catch (const std::invalid_argument& e) {
    exit_code = app.exit(CLI::ValidationError("--script", e.what()));
    return std::nullopt;
  }
  return c;
}

}  // namespace cgw::sim
