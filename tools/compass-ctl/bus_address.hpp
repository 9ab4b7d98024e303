// compass-ctl on a network-managed bus (NMEA 2000, J1939: ISO 11783-5 / J1939-81 address claim):
// finding the gateway by its NAME among the address claims seen, and claiming the tool's own
// address before it sends a command. Pure: frames and `now` (seconds, monotonic) in, frames out.
// PGN 60928 (Address Claim) and 59904 (Request) have one wire format in both profiles, so one
// codec (can/nmea2000's) frames them for both.
//
// The tool claims with a NAME of its own (self-configurable, identity number from the caller's
// seed: pid and time) through the gateway's own claim machine (can/netmgmt/address_claimer.hpp):
// the preferred address (--tool-address), 250 ms uncontested before anything else is sent, and
// the next free address of the profile's range when a lower NAME takes it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <linux/can.h>

#include "can/netmgmt/address_claimer.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"

namespace cgw::ctl {

struct ClaimSeen {
  std::uint8_t address = 0;
  std::uint64_t name = 0;

  friend bool operator==(const ClaimSeen&, const ClaimSeen&) = default;
};

// The claim a frame carries (PGN 60928, 8 bytes); source 254 is a cannot-claim.
std::optional<ClaimSeen> claim_in(const can_frame& f) noexcept;
// The destination of a request for PGN 60928 that `f` is, if it is one.
std::optional<std::uint8_t> claim_request_in(const can_frame& f) noexcept;
// An ISO Request for `pgn` from `source` (254 before the tool has an address) to `destination`.
can_frame request_frame(std::uint32_t pgn, std::uint8_t source,
                        std::uint8_t destination = 255) noexcept;

// A compass-gateway's NAME: the rules' manufacturer code, function and (when set) device class.
bool is_gateway_name(std::uint64_t name, const NetworkRules& r) noexcept;
// The gateways among the claims seen, in the order they came: one entry per NAME, at the address
// it claimed last, without those that claimed cannot-claim last.
std::vector<ClaimSeen> gateways_among(std::span<const ClaimSeen> claims, const NetworkRules& r);

// The tool's NAME: self-configurable, the rules' function, class and industry group.
std::uint64_t tool_name(const NetworkRules& r, std::uint32_t seed) noexcept;

class ToolClaim {
 public:
  ToolClaim(const NetworkRules& r, std::uint64_t name, std::uint8_t preferred_address);

  // Claims seen before the start (a discovery): their addresses are known to be taken.
  void learn(const ClaimSeen& c, double now_s);
  std::vector<can_frame> start(double now_s);
  // Claims and requests for claims; other frames return nothing.
  std::vector<can_frame> on_frame(const can_frame& f, double now_s);
  std::vector<can_frame> on_tick(double now_s);

  std::optional<double> next_wakeup_s() const noexcept;
  // The address commands may be sent from: only after the claim stood 250 ms.
  std::optional<std::uint8_t> address() const noexcept { return claimer_.address(); }
  bool lost() const noexcept { return claimer_.state() == can::netmgmt::ClaimState::cannot_claim; }
  std::uint64_t name() const noexcept { return claimer_.settings().name; }

 private:
  std::vector<can_frame> frames_of(const can::netmgmt::ClaimActions& actions) const;

  can::netmgmt::AddressClaimer claimer_;
};

}  // namespace cgw::ctl
