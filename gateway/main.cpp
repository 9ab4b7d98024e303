// compass-gateway: reads the compass on a serial line, compensates its installation error and
// puts heading, attitude and field on CAN; calibrates on command over CAN. Configuration:
// docs/configuration.md (exit status 2 for a bad value, naming the key).
#include <cstdio>
#include <exception>
#include <iostream>
#include <variant>

#include <boost/asio/io_context.hpp>

#include "can/dbc_writer.hpp"
#include "can/j1939/j1939_dbc.hpp"
#include "can/nmea2000/n2k_dbc.hpp"
#include "gateway/config/config_loader.hpp"
#include "gateway/gateway_app.hpp"
#include "gateway/logging/logging.hpp"

int main(int argc, char** argv) {
  using namespace cgw::gateway;
  CLI::App app{
      "compass-gateway: electronic compass -> CAN gateway with installation-error "
      "compensation and rotation calibration over CAN"};
  bool print_dbc = false;
  app.add_flag("--print-dbc", print_dbc,
               "Print the DBC of the configured profile and identifiers and exit: native (node "
               "id, base id, 11/29-bit; with the defaults the shipped dbc/compass_gateway.dbc) "
               "nmea2000 (preferred address, manufacturer code; with the defaults the shipped "
               "dbc/compass_gateway_nmea2000.dbc) or j1939 (preferred address; with the defaults "
               "dbc/compass_gateway_j1939.dbc)");
  const ConfigOutcome outcome = load_config(app, argc, argv);
  if (const auto* err = std::get_if<ConfigError>(&outcome)) {
    std::cerr << "compass-gateway: " << err->message << "\n";
    return kConfigErrorExitStatus;
  }
  if (const auto* info = std::get_if<InformationRequested>(&outcome)) {
    std::cout << info->text;
    return 0;
  }
  const GatewayConfig& config = std::get<GatewayConfig>(outcome);
  if (print_dbc) {
    if (config.can.profile == ProfileKind::j1939) {
      // The service tool's address in the DBC must differ from the gateway's.
      const std::uint8_t a = config.j1939.preferred_address;
      std::cout << cgw::can::j1939::j1939_dbc_text(a, a == 249 ? 250 : 249);
    } else if (config.can.profile == ProfileKind::nmea2000) {
      std::cout << cgw::can::n2k::n2k_dbc_text(config.nmea2000.preferred_address,
                                               cgw::can::n2k::kDefaultToolAddress,
                                               config.nmea2000.manufacturer_code);
    } else {
      std::cout << cgw::can::dbc_text(id_scheme(config.can));
    }
    return 0;
  }

  auto log = setup_logging(config.log.level);
  try {
    boost::asio::io_context io;
    GatewayApp gateway(io, config, log);
    gateway.start();
    io.run();
  } catch (const std::exception& e) {
    log->critical("compass-gateway: {}", e.what());
    return 1;
  }
  return 0;
}
