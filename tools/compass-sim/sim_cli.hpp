// compass-sim's command line (CLI11) -> SimConfig. `compass-sim --help` lists every option.
#pragma once

#include <optional>

#include "tools/compass-sim/sim_config.hpp"

namespace cgw::sim {

// Returns the configuration, or nothing with `exit_code` set (--help: 0, a bad option: non-zero,
// after CLI11 has printed the message).
std::optional<SimConfig> parse_sim_cli(int argc, char** argv, int& exit_code);

}  // namespace cgw::sim
