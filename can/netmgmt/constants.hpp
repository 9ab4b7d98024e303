// The addresses and parameter group numbers of network management that every profile shares
// (SAE J1939-81 / ISO 11783-5, J1939-21 / ISO 11783-3 for the request, NMEA 2000 uses the same
// numbers). Source addresses are 8-bit: 0..253 are node addresses, 254 is the null address (the
// source of a "cannot claim"; also a request's source before a node has an address), 255 the
// global destination. PGNs are the 18-bit numbers, not CAN identifiers.
#pragma once

#include <cstdint>

namespace cgw::can::netmgmt {

inline constexpr std::uint8_t kMaxNodeAddress = 253;  // the highest address a node may claim
inline constexpr std::uint8_t kNullAddress = 254;     // "no address": source of a cannot-claim
inline constexpr std::uint8_t kGlobalAddress = 255;   // destination "everybody"

inline constexpr std::uint32_t kPgnAcknowledgement = 59392;   // 0xE800, ISO Acknowledgement
inline constexpr std::uint32_t kPgnRequest = 59904;           // 0xEA00, ISO Request (3 bytes)
inline constexpr std::uint32_t kPgnAddressClaim = 60928;      // 0xEE00, ISO Address Claim (NAME)
inline constexpr std::uint32_t kPgnCommandedAddress = 65240;  // 0xFED8, J1939-81 (9 bytes, TP)

}  // namespace cgw::can::netmgmt
