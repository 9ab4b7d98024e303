// Everything compass-sim is told on its command line (tools/compass-sim/sim_cli.cpp), in our
// units: degrees at the edges converted to radians where the model wants them, microtesla, and
// seconds of SIMULATED time (--time-scale K makes simulated time run K times faster than wall
// time, so a 36 s swing takes 3 s with K = 12).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gateway/serial/protocol.hpp"
#include "tools/compass-sim/device_emulator.hpp"
#include "tools/compass-sim/fault_injector.hpp"
#include "tools/compass-sim/motion_script.hpp"
#include "tools/compass-sim/sensor_model.hpp"
#include "tools/compass-sim/sentence_format.hpp"

namespace cgw::sim {

struct SimConfig {
  serial::Protocol protocol = serial::Protocol::hmr3300;
  double rate_hz = 8.0;
  std::uint64_t seed = 1;
  std::optional<std::string> link;
  std::optional<std::string> truth_path;
  std::optional<double> duration_s;
  double time_scale = 1.0;
  bool start_on_open = false;

  std::string script = "rotate 360 36";
  CarrierPose initial;
  EarthField field;
  Mounting mounting;
  SensorErrors errors;

  HmrMode hmr_mode = HmrMode::heading;
  bool banner = true;
  FormatOptions format;
  std::vector<Sentence> sentences;  // hmr3000 / nmea; empty: the protocol's default

  FaultOptions faults;
  std::vector<double> disconnect_after_s;
  double disconnect_pause_s = 1.0;
  bool verbose = false;  // log every line sent
};

}  // namespace cgw::sim
