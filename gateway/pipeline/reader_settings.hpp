// The serial reader's configuration (gateway/serial/serial_reader.hpp) from the gateway's
// ([serial] of docs/configuration.md), in one place so that the daemon and the tests build it
// the same way: device, baud, parser options, scale overrides, no-data timeout, the heading
// source lock and the init commands sent after every (re)connect.
#pragma once

#include "gateway/config/gateway_config.hpp"
#include "gateway/serial/serial_reader.hpp"

namespace cgw::gateway {

serial::ReaderConfig reader_config(const GatewayConfig& config);

}  // namespace cgw::gateway
