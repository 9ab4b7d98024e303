// The NMEA 2000 profile's DBC text, generated from the NMEA 2000 catalog
// (can/nmea2000/n2k_catalog.hpp) by the generic DBC writer (can/dbc_writer.hpp). The shipped
// dbc/compass_gateway_nmea2000.dbc is n2k_dbc_text() with the defaults (gateway at source
// address 35, service tool at 249, manufacturer code 2046); a test and the build compare them.
//
// It describes the single-frame standard PGNs the gateway sends (127250, 127251, 127257, 127258)
// and its proprietary PGNs, as 29-bit identifiers of those addresses: a DBC matches whole
// identifiers, so it decodes only frames from (and, for 61184, to) these addresses. Fast-packet
// PGNs (126996 Product Information, 126464 PGN List) cannot be described in a DBC (it has no
// notion of reassembling frames); network management (ISO 59392/59904/60928, 126993 Heartbeat)
// is left out. Units as in the catalog: rad, rad/s, d; deg, %, uT for the proprietary PGNs.
#pragma once

#include <cstdint>
#include <string>

#include "can/nmea2000/n2k_catalog.hpp"

namespace cgw::can::n2k {

std::string n2k_dbc_text(std::uint8_t gateway_address = kDefaultGatewayAddress,
                         std::uint8_t tool_address = kDefaultToolAddress,
                         std::uint16_t manufacturer_code = kDefaultManufacturerCode);

// The identifier message `m` has in that DBC.
canid_t n2k_dbc_can_id(const N2kMessageSpec& m, std::uint8_t gateway_address,
                       std::uint8_t tool_address) noexcept;

}  // namespace cgw::can::n2k
