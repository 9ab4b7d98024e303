#include "tools/compass-sim/motion_script.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cgw::sim {
namespace {

std::vector<std::string> split_commands(std::string_view text) {
  std::vector<std::string> out;
  std::string current;
  for (char c : text) {
    if (c == ';' || c == '\n') {
      out.push_back(current);
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  out.push_back(current);
  return out;
}

constexpr double kDeg = std::numbers::pi / 180.0;

// Vibration: frequencies (Hz) and amplitudes (deg) of the sines on pitch and roll; yaw gets a
// fifth of it. Incommensurate with the usual output rates, so the samples see it as noise.
constexpr double kVibrationHz[3] = {2.3, 5.7, 11.1};
constexpr double kVibrationDeg[3] = {0.15, 0.10, 0.05};

}  // namespace

Eigen::Vector3d FieldDisturbance::field_nav_uT() const noexcept {
  const double az = azimuth_deg * kDeg, dip = dip_deg * kDeg;
  return strength_uT *
         Eigen::Vector3d(std::cos(dip) * std::cos(az), std::cos(dip) * std::sin(az), std::sin(dip));
}

double MotionScript::add_drive(double t, CarrierPose& pose, double minutes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  if (vibration_phase_.empty()) {
    for (int i = 0; i < 9; ++i)
      vibration_phase_.push_back(2.0 * std::numbers::pi * unit(rng));
  }
  const CarrierPose before = pose;
  const auto road = [&] {
    pose.plane_pitch_deg = std::clamp(2.0 * normal(rng), -6.0, 6.0);
    pose.plane_roll_deg = std::clamp(1.5 * normal(rng), -4.0, 4.0);
  };
  const double end = t + minutes * 60.0;
  bool straight = true;
  while (t < end) {
    road();
    if (straight) {
      const double d = std::min(10.0 + 50.0 * unit(rng), end - t);
      pieces_.push_back({t, t + d, pose, 0.0, true});
      t += d;
    } else {
      const double angle = (20.0 + 160.0 * unit(rng)) * (unit(rng) < 0.5 ? -1.0 : 1.0);
      const double rate = 5.0 + 20.0 * unit(rng);
      const double d = std::min(std::abs(angle) / rate, end - t);
      const double signed_rate = angle > 0.0 ? rate : -rate;
      pieces_.push_back({t, t + d, pose, signed_rate, true});
      pose.rotation_deg += signed_rate * d;
      t += d;
    }
    straight = !straight;
  }
  pose.plane_pitch_deg = before.plane_pitch_deg;
  pose.plane_roll_deg = before.plane_roll_deg;
  pieces_.push_back({t, t, pose, 0.0, false});
  return t;
}

CarrierPose MotionScript::vibrate(CarrierPose pose, double t_s) const noexcept {
  if (vibration_phase_.size() < 9) return pose;
  double axis[3] = {0.0, 0.0, 0.0};
  for (int a = 0; a < 3; ++a) {
    for (int k = 0; k < 3; ++k) {
      const double phase = vibration_phase_[static_cast<std::size_t>(3 * a + k)];
      axis[a] +=
          kVibrationDeg[k] * std::sin(2.0 * std::numbers::pi * kVibrationHz[k] * t_s + phase);
    }
  }
  pose.plane_pitch_deg += axis[0];
  pose.plane_roll_deg += axis[1];
  pose.rotation_deg += 0.2 * axis[2];
  return pose;
}

const MountChange* MotionScript::mount_at(double t_s) const noexcept {
  const MountChange* found = nullptr;
  for (const MountChange& m : mounts_) {
    if (m.t_s <= t_s) found = &m;
  }
  return found;
}

Eigen::Vector3d MotionScript::disturbance_nav_uT(double t_s) const noexcept {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const FieldDisturbance& d : disturbances_) {
    if (t_s >= d.t0_s && t_s < d.t1_s) sum += d.field_nav_uT();
  }
  return sum;
}

MotionScript MotionScript::parse(std::string_view text, CarrierPose initial) {
  MotionScript script;
  CarrierPose pose = initial;
  double t = 0.0;
  for (const std::string& command : split_commands(text)) {
    std::istringstream in(command);
    std::string verb;
    if (!(in >> verb)) continue;  // empty command
    std::vector<double> args;
    double v = 0.0;
    while (in >> v)
      args.push_back(v);
    if (!in.eof()) throw std::invalid_argument("motion script: bad number in '" + command + "'");
    const auto need = [&](std::size_t n, std::size_t most = 0) {
      if (args.size() < n || args.size() > std::max(n, most)) {
        throw std::invalid_argument("motion script: '" + verb + "' takes " + std::to_string(n) +
                                    (most > n ? " to " + std::to_string(most) : std::string()) +
                                    " numbers, in '" + command + "'");
      }
      for (double a : args) {
        if (!std::isfinite(a)) throw std::invalid_argument("motion script: '" + command + "'");
      }
    };
    const auto duration = [&](double d) {
      if (d < 0.0)
        throw std::invalid_argument("motion script: negative duration in '" + command + "'");
      return d;
    };
    if (verb == "hold") {
      need(2);
      pose.rotation_deg = args[0];
      const double d = duration(args[1]);
      script.pieces_.push_back({t, t + d, pose, 0.0});
      t += d;
    } else if (verb == "wait") {
      need(1);
      const double d = duration(args[0]);
      script.pieces_.push_back({t, t + d, pose, 0.0});
      t += d;
    } else if (verb == "rotate") {
      need(2);
      const double d = duration(args[1]);
      if (d == 0.0) {
        pose.rotation_deg += args[0];
      } else {
        script.pieces_.push_back({t, t + d, pose, args[0] / d});
        pose.rotation_deg += args[0];
        t += d;
      }
    } else if (verb == "tilt") {
      need(2);
      pose.plane_pitch_deg = args[0];
      pose.plane_roll_deg = args[1];
      if (std::abs(args[0]) >= 90.0 || std::abs(args[1]) > 180.0) {
        throw std::invalid_argument("motion script: tilt out of range in '" + command + "'");
      }
      script.pieces_.push_back({t, t, pose, 0.0});
    } else if (verb == "drive") {
      need(1, 2);
      const double minutes = duration(args[0]);
      // A day at most: the drive is expanded into pieces up front (about 100 per hour).
      if (minutes > 1440.0) {
        throw std::invalid_argument("motion script: a drive of at most 1440 minutes, in '" +
                                    command + "'");
      }
      const double seed = args.size() > 1 ? args[1] : 1.0;
      if (seed < 0.0 || seed != std::floor(seed) || seed > 9.0e15) {
        throw std::invalid_argument("motion script: the seed must be a whole number in '" +
                                    command + "'");
      }
      t = script.add_drive(t, pose, minutes, static_cast<std::uint64_t>(seed));
    } else if (verb == "remount") {
      need(2);
      if (std::abs(args[0]) >= 90.0 || std::abs(args[1]) >= 90.0) {
        throw std::invalid_argument("motion script: remount out of range in '" + command + "'");
      }
      script.mounts_.push_back({t, args[0], args[1]});
    } else if (verb == "disturb") {
      need(2, 4);
      if (args.size() == 3) {
        throw std::invalid_argument(
            "motion script: 'disturb' takes the azimuth and the dip "
            "together, in '" +
            command + "'");
      }
      FieldDisturbance d;
      d.t0_s = t;
      d.t1_s = t + duration(args[1]);
      d.strength_uT = args[0];
      if (args.size() == 4) {
        d.azimuth_deg = args[2];
        d.dip_deg = args[3];
      }
      script.disturbances_.push_back(d);
    } else {
      throw std::invalid_argument("motion script: unknown command '" + verb +
                                  "' (hold, rotate, wait, tilt, drive, remount, disturb)");
    }
  }
  script.final_ = pose;
  return script;
}

CarrierPose MotionScript::at(double t_s) const noexcept {
  for (const Piece& p : pieces_) {
    if (t_s < p.t1) {
      CarrierPose pose = p.start;
      pose.rotation_deg += p.rate_deg_per_s * std::max(0.0, t_s - p.t0);
      return p.vibration ? vibrate(pose, t_s) : pose;
    }
  }
  return final_;
}

}  // namespace cgw::sim
