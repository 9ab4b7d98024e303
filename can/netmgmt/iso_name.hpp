// The 64-bit NAME of a control function (a node) in ISO 11783-5 / SAE J1939-81 network management,
// which NMEA 2000 uses unchanged: PGN 60928 ISO Address Claim carries it as 8 little-endian bytes.
// The NAME is both an identity and a priority: in an address-claim contest the numerically smaller
// NAME wins. Field names follow J1939-81; each comment gives the NMEA 2000 (canboat) name. There
// are no physical units here: every field is a code or a number. Bits, from bit 0 of the uint64:
//
//   0-20 identity number   21-31 manufacturer code   32-34 ECU instance   35-39 function instance
//   40-47 function   48 reserved   49-55 vehicle system   56-59 vehicle system instance
//   60-62 industry group   63 arbitrary address capable
//
// Also the default unique number of the gateway: identity_number_from() hashes a stable text
// (the serial device path, /etc/machine-id) so that the NAME, and with it the claimed address,
// stays the same across restarts without a configured serial number.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace cgw::can::netmgmt {

// Industry groups (J1939-81 / ISO 11783-1). A NAME's function codes >= 128 mean different things
// in different groups, so the group is part of the identity.
namespace industry_group {
inline constexpr std::uint8_t kGlobal = 0;
inline constexpr std::uint8_t kOnHighway = 1;
inline constexpr std::uint8_t kAgricultural = 2;
inline constexpr std::uint8_t kConstruction = 3;
inline constexpr std::uint8_t kMarine = 4;  // NMEA 2000
inline constexpr std::uint8_t kIndustrial = 5;
}  // namespace industry_group

struct IsoName {
  std::uint32_t identity_number = 0;         // 21 bits; N2K "Unique Number" (serial number)
  std::uint16_t manufacturer_code = 0;       // 11 bits; assigned by SAE / NMEA
  std::uint8_t ecu_instance = 0;             // 3 bits; N2K "Device Instance Lower"
  std::uint8_t function_instance = 0;        // 5 bits; N2K "Device Instance Upper"
  std::uint8_t function = 0;                 // 8 bits; N2K "Device Function" (140 = attitude)
  bool reserved = false;                     // bit 48; J1939 "reserved", N2K "spare": send 0
  std::uint8_t vehicle_system = 0;           // 7 bits; N2K "Device Class" (60 = Navigation)
  std::uint8_t vehicle_system_instance = 0;  // 4 bits; N2K "System Instance"
  std::uint8_t industry_group = 0;           // 3 bits; see industry_group:: (4 = marine)
  bool arbitrary_address_capable = false;    // bit 63; 1 for every NMEA 2000 device

  friend constexpr bool operator==(const IsoName&, const IsoName&) noexcept = default;
};

inline constexpr std::uint32_t kIdentityNumberMask = (1u << 21) - 1;

// The NAME as the uint64 that contests compare and that goes on the wire (little-endian). Fields
// wider than their bit width are truncated to it: call first_invalid_field() first.
constexpr std::uint64_t pack(const IsoName& n) noexcept {
  using U = std::uint64_t;
  return (U{n.identity_number} & kIdentityNumberMask) | ((U{n.manufacturer_code} & 0x7FF) << 21) |
         ((U{n.ecu_instance} & 0x7) << 32) | ((U{n.function_instance} & 0x1F) << 35) |
         (U{n.function} << 40) | (U{n.reserved} << 48) | ((U{n.vehicle_system} & 0x7F) << 49) |
         ((U{n.vehicle_system_instance} & 0xF) << 56) | ((U{n.industry_group} & 0x7) << 60) |
         (U{n.arbitrary_address_capable} << 63);
}

constexpr IsoName unpack(std::uint64_t v) noexcept {
  IsoName n;
  n.identity_number = static_cast<std::uint32_t>(v & kIdentityNumberMask);
  n.manufacturer_code = static_cast<std::uint16_t>((v >> 21) & 0x7FF);
  n.ecu_instance = static_cast<std::uint8_t>((v >> 32) & 0x7);
  n.function_instance = static_cast<std::uint8_t>((v >> 35) & 0x1F);
  n.function = static_cast<std::uint8_t>((v >> 40) & 0xFF);
  n.reserved = ((v >> 48) & 1) != 0;
  n.vehicle_system = static_cast<std::uint8_t>((v >> 49) & 0x7F);
  n.vehicle_system_instance = static_cast<std::uint8_t>((v >> 56) & 0xF);
  n.industry_group = static_cast<std::uint8_t>((v >> 60) & 0x7);
  n.arbitrary_address_capable = ((v >> 63) & 1) != 0;
  return n;
}

// The name of the first field that does not fit its bit width, for configuration errors
// ("[nmea2000] manufacturer_code: out of range"); nullopt when every field fits.
constexpr std::optional<std::string_view> first_invalid_field(const IsoName& n) noexcept {
  if (n.identity_number > kIdentityNumberMask) return "identity_number";
  if (n.manufacturer_code > 0x7FF) return "manufacturer_code";
  if (n.ecu_instance > 0x7) return "ecu_instance";
  if (n.function_instance > 0x1F) return "function_instance";
  if (n.vehicle_system > 0x7F) return "vehicle_system";
  if (n.vehicle_system_instance > 0xF) return "vehicle_system_instance";
  if (n.industry_group > 0x7) return "industry_group";
  return std::nullopt;
}

// Whether a packed NAME lets its node pick another address when it loses a contest.
constexpr bool arbitrary_address_capable(std::uint64_t name) noexcept {
  return (name >> 63) != 0;
}

// The 8 data bytes of PGN 60928 (little-endian, byte 0 = bits 0-7) and back.
constexpr std::array<std::uint8_t, 8> to_bytes(std::uint64_t name) noexcept {
  std::array<std::uint8_t, 8> b{};
  for (std::size_t i = 0; i < b.size(); ++i)
    b[i] = static_cast<std::uint8_t>(name >> (8 * i));
  return b;
}

constexpr std::uint64_t name_from_bytes(std::span<const std::uint8_t, 8> b) noexcept {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    v |= std::uint64_t{b[i]} << (8 * i);
  return v;
}

// 32-bit FNV-1a (offset basis 2166136261, prime 16777619) over the bytes of `text`.
constexpr std::uint32_t fnv1a32(std::string_view text) noexcept {
  std::uint32_t h = 2166136261u;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 16777619u;
  }
  return h;
}

// A 21-bit identity number derived from a text that is stable across restarts: FNV-1a 32 of the
// text without leading and trailing ASCII white space (so "/etc/machine-id" read with or without
// its newline gives the same number), folded to 21 bits by XOR-ing the top 11 bits into the low
// 21 (h >> 21 ^ h & 0x1FFFFF), which keeps every input bit in play. Not unique by construction:
// two texts collide with probability 2^-21, so installations with many gateways on one bus
// should configure the number (a collision of whole NAMEs needs every other field equal too).
constexpr std::uint32_t identity_number_from(std::string_view stable_text) noexcept {
  constexpr std::string_view kSpace = " \t\r\n\v\f";
  const auto first = stable_text.find_first_not_of(kSpace);
  if (first == std::string_view::npos) {
    stable_text = {};
  } else {
    stable_text = stable_text.substr(first, stable_text.find_last_not_of(kSpace) - first + 1);
  }
  const std::uint32_t h = fnv1a32(stable_text);
  return (h >> 21) ^ (h & kIdentityNumberMask);
}

}  // namespace cgw::can::netmgmt
