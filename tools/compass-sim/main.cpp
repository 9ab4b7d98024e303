// compass-sim: a physically faithful serial compass on a pseudo-terminal, for the gateway's
// end-to-end tests and for development without hardware. See docs/serial-input.md.
#include <atomic>
#include <csignal>
#include <iostream>
#include <system_error>

#include "tools/compass-sim/sim_cli.hpp"
#include "tools/compass-sim/sim_runner.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) {
  g_stop.store(true);
}

}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  const auto config = cgw::sim::parse_sim_cli(argc, argv, exit_code);
  if (!config) return exit_code;

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);  // a test that stopped reading our stdout must not kill us

  try {
    return cgw::sim::run_simulator(*config, g_stop, std::cout, std::cerr);
  } catch (const std::system_error& e) {
    std::cerr << "compass-sim: " << e.what() << '\n';
    return 1;
  }
}
