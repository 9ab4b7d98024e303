// The generic codec of the NMEA 2000 catalog (can/nmea2000/n2k_catalog.hpp): packs and unpacks
// any single-frame message signal by signal (physical values in the signal's unit, nullopt <->
// the not-available raw value, the out-of-range rules of can/signal_codec.hpp), forms the
// identifier from a route, and reads the proprietary header. The typed codecs and compass-decode
// are built on it. Pure and noexcept.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include <linux/can.h>

#include "can/nmea2000/n2k_catalog.hpp"
#include "can/nmea2000/n2k_id.hpp"
#include "can/signal_codec.hpp"

namespace cgw::can::n2k {

// Where a frame goes: our source address, the destination (PDU1 PGNs only; global by default),
// and the priority (nullopt: the PGN's default priority from the catalog or canboat).
struct N2kRoute {
  std::uint8_t source = kDefaultGatewayAddress;
  std::uint8_t destination = kGlobalAddress;
  std::optional<std::uint8_t> priority{};

  friend bool operator==(const N2kRoute&, const N2kRoute&) = default;
};

// A decoded message with the identifier it came with (source, destination, priority).
template <class M>
struct Received {
  N2kId id{};
  M message{};
};

N2kId id_for(std::uint32_t pgn, std::uint8_t default_priority, const N2kRoute& r) noexcept;
N2kId id_for(const N2kMessageSpec& m, const N2kRoute& r) noexcept;

// The 16-bit proprietary header: manufacturer code (11 bits), 2 reserved 1-bits, industry code.
constexpr std::uint16_t proprietary_header(std::uint16_t manufacturer_code,
                                           std::uint8_t industry = kIndustryMarine) noexcept {
  return static_cast<std::uint16_t>((manufacturer_code & 0x7FFu) | 0x1800u |
                                    (static_cast<unsigned>(industry & 0x7u) << 13));
}
struct ProprietaryHeader {
  std::uint16_t manufacturer_code = 0;
  std::uint8_t industry_code = 0;

  friend bool operator==(const ProprietaryHeader&, const ProprietaryHeader&) = default;
};
// nullopt when the payload has fewer than 2 bytes.
std::optional<ProprietaryHeader> read_proprietary_header(
    std::span<const std::uint8_t> payload) noexcept;

// A whole frame of `m` from raw values in catalog order (missing trailing values are
// not-available, the proprietary header is set from `manufacturer_code` whatever the raw values
// say, reserved bits are 1s).
can_frame encode_raw(const N2kMessageSpec& m, const N2kId& id, std::span<const std::int64_t> raw,
                     std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;

// ... and from physical values (nullopt = not available); header signals are ignored.
can_frame encode_physical(const N2kMessageSpec& m, const N2kId& id,
                          std::span<const std::optional<double>> physical,
                          std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;

// Every signal of `m` from `payload` (bits beyond the payload read as 1s), in catalog order.
DecodedSignals decode_signals(const N2kMessageSpec& m,
                              std::span<const std::uint8_t> payload) noexcept;

// The data bytes of a data frame (empty for remote and error frames).
std::span<const std::uint8_t> payload_of_frame(const can_frame& f) noexcept;

// The data lengths a frame of `m` may have: m.dlc; ISO Request also 4..8 (padded senders).
bool accepts_length(const N2kMessageSpec& m, std::size_t len) noexcept;

// True when `f` is an extended data frame of m.pgn with an accepted length and, for proprietary
// messages, the given manufacturer code and the Marine industry code.
bool is_message(const N2kMessageSpec& m, const can_frame& f,
                std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;

// The catalog message `f` is, or nullptr: by PGN, layout and (proprietary) header. 61184 frames
// are CalibrationCommand when addressed to `gateway_address`, CalibrationCommandAck when sent by
// it, else neither.
const N2kMessageSpec* identify(const can_frame& f, std::uint16_t manufacturer_code,
                               std::uint8_t gateway_address) noexcept;

}  // namespace cgw::can::n2k
