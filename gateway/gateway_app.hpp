// The compass-gateway daemon on one Boost.Asio io_context: it wires the serial reader
// (gateway/serial), the compensation (gateway/pipeline/sample_processor.hpp), the calibration
// session (gateway/calibration) and store (gateway/persistence), the network profile
// (gateway/profiles) and the CAN transport (can/) together. Handlers stay thin: they
// turn I/O and timers into events for the pure parts and perform the actions those return. The only
// work off the I/O thread is the estimator and the durable write, on a one-thread worker pool;
// their completions come back to the I/O thread as events.
//
// Shutdown (SIGINT/SIGTERM or request_shutdown()): a durable write in progress completes first,
// then the reader and the transport close and run() returns.
#pragma once

#include <memory>

#include <boost/asio/io_context.hpp>
#include <spdlog/logger.h>

#include "gateway/config/gateway_config.hpp"

namespace cgw::gateway {

class GatewayApp {
 public:
  // Throws std::system_error / std::invalid_argument on start-up misconfiguration (no such CAN
  // interface, CAN not supported by the kernel, a bad serial setting), with the errno text.
  GatewayApp(boost::asio::io_context& io, GatewayConfig config,
             std::shared_ptr<spdlog::logger> log);
  ~GatewayApp();
  GatewayApp(const GatewayApp&) = delete;
  GatewayApp& operator=(const GatewayApp&) = delete;

  void start();
  void request_shutdown();

 private:
  class Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace cgw::gateway
