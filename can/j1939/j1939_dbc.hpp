// The J1939 profile's DBC text, generated from the J1939 catalog (can/j1939/j1939_catalog.hpp)
// by the generic DBC writer (can/dbc_writer.hpp) plus the attributes DBC tools expect of a J1939
// database: ProtocolType "J1939", every message VFrameFormat J1939PG (the enum "StandardCAN",
// "ExtendedCAN","reserved","J1939PG"), and the SPN signal attribute on every standard parameter.
// The shipped dbc/compass_gateway_j1939.dbc is j1939_dbc_text() with the defaults (gateway at
// source address 128, service tool at 249); a test and the build compare them.
//
// Messages are 29-bit identifiers of those addresses. A J1939-aware tool matches broadcast PGNs
// from any source by PGN; others match whole identifiers. DM1/DM2 are not described: their
// length varies with the number of DTCs (multi-frame through the transport protocol), which a DBC
// cannot express. Units as in the catalog.
#pragma once

#include <cstdint>
#include <string>

#include "can/j1939/j1939_catalog.hpp"

namespace cgw::can::j1939 {

// Throws std::invalid_argument when the two addresses are equal (commands and acks would share
// one identifier).
std::string j1939_dbc_text(std::uint8_t gateway_address = kDefaultGatewayAddress,
                           std::uint8_t tool_address = kDefaultToolAddress);

// The identifier message `m` has in that DBC (kernel form, CAN_EFF_FLAG set).
canid_t j1939_dbc_can_id(const J1939MessageSpec& m, std::uint8_t gateway_address,
                         std::uint8_t tool_address) noexcept;

}  // namespace cgw::can::j1939
