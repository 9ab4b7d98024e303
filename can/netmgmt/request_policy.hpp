// What to do with an ISO Request (PGN 59904; J1939-21, ISO 11783-3, NMEA 2000): a node asks for
// one PGN, either from everybody (destination 255) or from one address. Pure and wire-neutral:
// the profile decodes the request (3 data bytes, the requested PGN little-endian), asks
// decide_request() and then sends the PGN, or an Acknowledgement (PGN 59392) with control byte
// 1 "NACK" to the requester, or nothing.
//
//   addressed to us, supported    -> Answer     addressed to us, unsupported -> Nack
//   global, supported             -> Answer     global, unsupported          -> Ignore
//   addressed to another node, or we have no address yet                     -> Ignore
//
// No NACK for a global request: J1939-21 and NMEA 2000 forbid it, since every node on the bus
// that lacks the PGN would answer at once. PGN 60928 (Address Claim) is always supported, with or
// without an address: the profile hands every request for it to AddressClaimer as
// RequestForAddressClaim{destination}, which answers with our claim, or with a (delayed)
// cannot-claim when we have no address; decide_request() never NACKs it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <variant>

#include "can/netmgmt/constants.hpp"

namespace cgw::can::netmgmt {

// Send the requested PGN (with "not available" values if there is no fresh data: the PGN is
// supported even when its data are not).
struct Answer {
  std::uint32_t pgn = 0;
  friend constexpr bool operator==(const Answer&, const Answer&) noexcept = default;
};
// Send an Acknowledgement, NACK, for `pgn` to the requester.
struct Nack {
  std::uint32_t pgn = 0;
  friend constexpr bool operator==(const Nack&, const Nack&) noexcept = default;
};
struct Ignore {
  friend constexpr bool operator==(const Ignore&, const Ignore&) noexcept = default;
};

using RequestDecision = std::variant<Answer, Nack, Ignore>;

// `own_address` is the address we may send from (AddressClaimer::address()); `supported` the
// PGNs we transmit or answer, in any order, 60928 included or not.
constexpr RequestDecision decide_request(std::uint32_t requested_pgn, std::uint8_t destination,
                                         std::optional<std::uint8_t> own_address,
                                         std::span<const std::uint32_t> supported) noexcept {
  const bool global = destination == kGlobalAddress;
  const bool to_us = own_address && destination == *own_address;
  if (requested_pgn == kPgnAddressClaim) {
    // The claimer decides (it answers a global request even without an address).
    return global || to_us ? RequestDecision{Answer{requested_pgn}} : RequestDecision{Ignore{}};
  }
  if (!own_address || (!global && !to_us)) return Ignore{};
  const bool known =
      std::find(supported.begin(), supported.end(), requested_pgn) != supported.end();
  if (known) return Answer{requested_pgn};
  if (to_us) return Nack{requested_pgn};
  return Ignore{};
}

}  // namespace cgw::can::netmgmt
