// compass-sim's main loop: a pty, the device emulator answering commands, one epoch of lines per
// 1/rate of simulated time, faults, disconnects, and the truth CSV. Runs until `stop` is set or
// --duration has passed. The first line on `out` is the pty slave path; after each simulated
// disconnect the new slave path is printed as a further line. `log` gets a line per event.
#pragma once

#include <atomic>
#include <ostream>

#include "tools/compass-sim/sim_config.hpp"

namespace cgw::sim {

// Returns the process exit status. Throws std::system_error when the pty cannot be set up.
int run_simulator(const SimConfig& config, const std::atomic<bool>& stop, std::ostream& out,
                  std::ostream& log);

}  // namespace cgw::sim
