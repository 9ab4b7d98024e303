#include "tools/compass-sim/motion_script.hpp"

#include <cmath>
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

}  // namespace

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
    const auto need = [&](std::size_t n) {
      if (args.size() != n) {
        throw std::invalid_argument("motion script: '" + verb + "' takes " + std::to_string(n) +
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
    } else {
      throw std::invalid_argument("motion script: unknown command '" + verb +
                                  "' (hold, rotate, wait, tilt)");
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
      return pose;
    }
  }
  return final_;
}

}  // namespace cgw::sim
