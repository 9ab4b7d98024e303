// J1939 (SAE J1939-21) 29-bit CAN identifiers and the PGNs and addresses of the gateway's J1939
// profile. The kernel's J1939 stack forms identifiers itself; these are for tools, tests and
// the DBC, which see whole frames. Pure and noexcept.
//
//   bits 28..26 priority (0 highest .. 7), 25 EDP, 24 DP, 23..16 PF, 15..8 PS, 7..0 source.
//   PF < 240 (PDU1, addressed): PS is the destination address, PGN = (EDP/DP << 16) | PF << 8.
//   PF >= 240 (PDU2, broadcast): PS is part of the PGN (group extension), destination global.
// E.g. 65256 Vehicle Direction/Speed, priority 6, from 0x80 = 0x18FEE880; 61184 Proprietary A
// from 0xF9 to 0x80, priority 6 = 0x18EF80F9.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include <linux/can.h>

#include "can/id_scheme.hpp"
#include "can/j1939/j1939_message.hpp"

namespace cgw::can::j1939 {

struct J1939Id {
  std::uint8_t priority = 6;  // 0..7, lower wins arbitration
  std::uint32_t pgn = 0;      // 18 bits; PDU1 PGNs have a low byte of 0
  std::uint8_t source = 0;
  std::uint8_t destination = kGlobalAddress;  // PDU1 only; PDU2 PGNs are always global

  friend bool operator==(const J1939Id&, const J1939Id&) = default;
};

// The profile's default addresses: the gateway claims 128 (0x80, the first of J1939's
// self-configurable range 128..247) unless configured otherwise; the service tool of the DBC is
// at 249 (0xF9, "off-board diagnostic-service tool #1" in J1939's preferred addresses).
inline constexpr std::uint8_t kDefaultGatewayAddress = 128;
using can::kDefaultToolAddress;  // the native protocol's (can/id_scheme.hpp): one name for both
inline constexpr std::uint8_t kMaxNodeAddress = 253;

// PF < 240: the PGN is addressed (PDU1).
constexpr bool is_pdu1_pgn(std::uint32_t pgn) noexcept {
  return ((pgn >> 8) & 0xFFu) < 240u;
}

// The kernel can_id (CAN_EFF_FLAG set). PDU1: the destination goes into PS (the PGN's low byte is
// ignored); PDU2: PS is the PGN's low byte. Fields are masked to their width.
canid_t to_can_id(const J1939Id& id) noexcept;

// nullopt for standard (11-bit), remote (RTR) and error frames.
std::optional<J1939Id> parse_can_id(canid_t id) noexcept;

// A data frame of `id` carrying `payload` (at most 8 bytes; more are cut off).
can_frame make_frame(const J1939Id& id, std::span<const std::uint8_t> payload) noexcept;

// ---- PGNs -------------------------------------------------------------------------------------
inline constexpr std::uint32_t kPgnTpDataTransfer = 60160;          // 0xEB00 TP.DT, PDU1
inline constexpr std::uint32_t kPgnTpConnectionManagement = 60416;  // 0xEC00 TP.CM, PDU1
inline constexpr std::uint32_t kPgnRequest = 59904;                 // 0xEA00, PDU1
inline constexpr std::uint32_t kPgnAddressClaimed = 60928;          // 0xEE00, PDU1
inline constexpr std::uint32_t kPgnProprietaryA = 61184;            // 0xEF00, PDU1, addressed
inline constexpr std::uint32_t kPgnSlopeSensorInformation = 61459;  // 0xF013 SSI
inline constexpr std::uint32_t kPgnDm1 = 65226;                     // 0xFECA active DTCs
inline constexpr std::uint32_t kPgnDm2 = 65227;                     // 0xFECB previously active
inline constexpr std::uint32_t kPgnVehicleDirectionSpeed = 65256;   // 0xFEE8 VDS
inline constexpr std::uint32_t kPgnProprietaryBFirst = 65280;       // 0xFF00, broadcast
inline constexpr std::uint32_t kPgnProprietaryBLast = 65535;        // 0xFFFF

// The native messages on Proprietary B: 0xFF40 + the native slot (can/id_scheme.hpp), the same
// PGNs as the native protocol's extended identifiers (0x18FF40nn..), so both agree on them. (The
// command pair is on Proprietary A 61184 in both.)
inline constexpr std::uint32_t kPgnCompassHeading = 0xFF40;     // 65344
inline constexpr std::uint32_t kPgnCompassField = 0xFF41;       // 65345
inline constexpr std::uint32_t kPgnCompassFieldRaw = 0xFF42;    // 65346
inline constexpr std::uint32_t kPgnCalibrationStatus = 0xFF45;  // 65349
inline constexpr std::uint32_t kPgnCalibrationResult = 0xFF46;  // 65350
inline constexpr std::uint32_t kPgnGatewayHealth = 0xFF47;      // 65351
inline constexpr std::uint32_t kPgnGatewayCounters = 0xFF48;    // 65352
inline constexpr std::uint32_t kPgnGatewayDrops = 0xFF49;       // 65353
inline constexpr std::uint32_t kPgnCompassIntegrity = 0xFF4A;   // 65354

constexpr bool is_proprietary_b(std::uint32_t pgn) noexcept {
  return pgn >= kPgnProprietaryBFirst && pgn <= kPgnProprietaryBLast;
}

}  // namespace cgw::can::j1939
