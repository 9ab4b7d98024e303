// NMEA 2000 (ISO 11783 / J1939) 29-bit CAN identifiers: priority, PGN, source and destination
// address, and the PGNs the gateway speaks. Pure and noexcept.
//
//   bits 28..26 priority (0 highest .. 7), 25 R / EDP (0 on NMEA 2000), 24 DP, 23..16 PF,
//   15..8 PS, 7..0 source address.
//   PF < 240 (PDU1, addressed): PS is the destination address, PGN = (R/DP << 16) | PF << 8.
//   PF >= 240 (PDU2, broadcast): PS is part of the PGN, the destination is global (0xFF).
// E.g. 127250 Vessel Heading, priority 2, from 0x23 = 0x09F11223; 60928 Address Claim to global,
// priority 6, from 0x23 = 0x18EEFF23 (canboat common.c, docs research §1.1).
#pragma once

#include <cstdint>
#include <optional>

#include <linux/can.h>

namespace cgw::can::n2k {

struct N2kId {
  std::uint8_t priority = 6;  // 0..7, lower wins arbitration
  std::uint32_t pgn = 0;      // 18 bits
  std::uint8_t source = 0;
  std::uint8_t destination = 0xFF;  // PDU1 only; PDU2 PGNs are always global

  friend bool operator==(const N2kId&, const N2kId&) = default;
};

inline constexpr std::uint8_t kGlobalAddress = 0xFF;
inline constexpr std::uint8_t kNullAddress = 0xFE;  // "cannot claim an address"

// PF < 240: the PGN is addressed (PDU1) and its low byte is 0.
constexpr bool is_pdu1(std::uint32_t pgn) noexcept {
  return ((pgn >> 8) & 0xFFu) < 240u;
}

// The kernel can_id (CAN_EFF_FLAG set). PDU1: the destination goes into PS (the PGN's low byte is
// ignored); PDU2: PS is the PGN's low byte. Out-of-range fields are masked to their width.
canid_t to_can_id(const N2kId& id) noexcept;

// nullopt for standard (11-bit), remote (RTR) and error frames.
std::optional<N2kId> parse_can_id(canid_t id) noexcept;

// ---- PGNs -------------------------------------------------------------------------------------
inline constexpr std::uint32_t kPgnIsoAcknowledgement = 59392;         // 0xE800, PDU1
inline constexpr std::uint32_t kPgnIsoRequest = 59904;                 // 0xEA00, PDU1
inline constexpr std::uint32_t kPgnIsoAddressClaim = 60928;            // 0xEE00, PDU1
inline constexpr std::uint32_t kPgnProprietaryAddressed = 61184;       // 0xEF00, PDU1, single frame
inline constexpr std::uint32_t kPgnIsoCommandedAddress = 65240;        // 0xFED8 (ISO transport)
inline constexpr std::uint32_t kPgnProprietaryBroadcastFirst = 65280;  // 0xFF00, single frame
inline constexpr std::uint32_t kPgnProprietaryBroadcastLast = 65535;   // 0xFFFF
inline constexpr std::uint32_t kPgnGroupFunction = 126208;             // 0x1ED00, fast packet, PDU1
inline constexpr std::uint32_t kPgnPgnList = 126464;                   // 0x1EE00, fast packet, PDU1
inline constexpr std::uint32_t kPgnHeartbeat = 126993;                 // 0x1F011
inline constexpr std::uint32_t kPgnProductInformation = 126996;        // 0x1F014, fast packet
inline constexpr std::uint32_t kPgnVesselHeading = 127250;             // 0x1F112
inline constexpr std::uint32_t kPgnRateOfTurn = 127251;                // 0x1F113
inline constexpr std::uint32_t kPgnAttitude = 127257;                  // 0x1F119
inline constexpr std::uint32_t kPgnMagneticVariation = 127258;         // 0x1F11A

// The gateway's proprietary single-frame PGNs (can/nmea2000/proprietary.hpp). 0xFF00 + the native
// slot, as the brief's decimal numbers give them (its hex 0xFF4x would be 65345..65352 and equal
// the native extended IDs 0x18FF4xnn): change here if the hex numbering is wanted.
inline constexpr std::uint32_t kPgnCompassField = 65281;            // 0xFF01
inline constexpr std::uint32_t kPgnCompassFieldRaw = 65282;         // 0xFF02
inline constexpr std::uint32_t kPgnCalibrationStatus = 65285;       // 0xFF05
inline constexpr std::uint32_t kPgnCalibrationResult = 65286;       // 0xFF06
inline constexpr std::uint32_t kPgnCalibrationResultSigma = 65288;  // 0xFF08

constexpr bool is_proprietary_single_frame(std::uint32_t pgn) noexcept {
  return pgn == kPgnProprietaryAddressed ||
         (pgn >= kPgnProprietaryBroadcastFirst && pgn <= kPgnProprietaryBroadcastLast);
}

}  // namespace cgw::can::n2k
