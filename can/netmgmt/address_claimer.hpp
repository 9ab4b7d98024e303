// The address claim of SAE J1939-81 / ISO 11783-5 (as NMEA 2000 uses it) as a pure state machine:
// handle(event, now) returns the actions to perform, next_wakeup() says when the next Tick is
// due. Wire-neutral: the events are what a profile decoded from PGN 60928 (Address Claim), 59904
// (Request for 60928) and 65240 (Commanded Address), and the actions are what it must encode;
// the NMEA 2000 and the J1939 profile differ only in their settings (candidate range). Addresses
// are 8-bit source addresses (constants.hpp); NAMEs are packed uint64 (iso_name.hpp), where the
// numerically smaller NAME has the higher priority. Time is `now`, a steady-clock time point.
//
//   idle --Start--> claiming(a) --250 ms uncontested--> claimed(a): may send data from a
//   claiming/claimed(a) --claim for a, lower NAME--> AAC: claiming(next free candidate)
//                                                    else or none free: cannot_claim
//   claiming/claimed(a) --claim for a, higher NAME--> re-send our claim (defend); claiming
//                                                     restarts its 250 ms, claimed keeps sending
//   any started state --CommandedAddress (if allowed)--> claiming(new address)
//
// Rules this machine applies that the standards leave open:
// - The address table holds, per address, the NAME whose claim for it came last (other nodes
//   only). An address is occupied while it has an entry; a NAME that claims another address or
//   cannot claim (source 254) releases its old entry. There is no expiry by time: a node sends
//   its claim only at power-up and when asked, so silence says nothing about a node being gone.
// - A claim with our own NAME from the address we claim is our own frame echoed (another socket
//   on the host, or CAN_RAW_RECV_OWN_MSGS) and is ignored: equal NAMEs have no winner. From any
//   other address it is a second device configured with our NAME (two gateways with the same
//   unique number): it is counted (duplicate_name_claims, for health reporting), its address is
//   occupied like any other, and we keep ours -- the two do not collide on the wire as long as
//   their addresses differ, and nothing on the bus could tell which of the two should yield.
// - The cannot-claim in answer to a request waits a pseudo-random 0..153 ms (J1939-81: 0.6 ms
//   times a random byte), so that several nodes without an address do not answer in the same
//   instant. The generator is SplitMix64 seeded with our NAME: deterministic for tests and
//   different from node to node, which is all the delay is for. The cannot-claim sent when we
//   lose our last chance of an address goes at once: it is not an answer to a request.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>
#include <vector>

#include "can/netmgmt/constants.hpp"
#include "can/netmgmt/iso_name.hpp"

namespace cgw::can::netmgmt {

using ClaimClock = std::chrono::steady_clock;

// A claim must stand uncontested this long before the node sends anything else (J1939-81,
// ISO 11783-5; canboat's CLAIM_TIMEOUT_MS, ttlappalainen's N2kAddressClaimTimeout).
inline constexpr ClaimClock::duration kClaimTimeout = std::chrono::milliseconds(250);
// The cannot-claim delay: a random 0..255 times 0.6 ms, so 0..153 ms.
inline constexpr std::chrono::microseconds kCannotClaimDelayStep{600};
inline constexpr std::chrono::microseconds kMaxCannotClaimDelay = 255 * kCannotClaimDelayStep;

// Inclusive range of addresses that self-configuration may pick from.
struct AddressRange {
  std::uint8_t first = 0;
  std::uint8_t last = 252;

  constexpr bool contains(std::uint8_t a) const noexcept { return a >= first && a <= last; }
  friend constexpr bool operator==(const AddressRange&, const AddressRange&) noexcept = default;
};

// NMEA 2000: any node address but 253 (253 addresses, as the standard's products do).
inline constexpr AddressRange kNmea2000Candidates{0, 252};
// J1939-81: the self-configurable addresses of industry groups (Table B2 of J1939).
inline constexpr AddressRange kJ1939SelfConfigurable{128, 247};

struct ClaimSettings {
  std::uint64_t name = 0;  // our packed NAME; bit 63 (AAC) decides whether we may move
  // Claimed first at Start: the configured or the persisted last address. It need not lie in
  // `candidates` (J1939 preferred addresses usually do not). nullopt: the first free candidate.
  std::optional<std::uint8_t> preferred_address;
  AddressRange candidates = kNmea2000Candidates;
  // J1939-81 Commanded Address (PGN 65240; N2K tools send it as a group function on 60928).
  bool accept_commanded_address = false;

  constexpr bool arbitrary_address_capable() const noexcept {
    return netmgmt::arbitrary_address_capable(name);
  }
};

// The first setting that the machine cannot work with, by name (for configuration errors):
// a preferred address above 253, a candidate range past 253 or with first > last.
std::optional<std::string_view> first_invalid_setting(const ClaimSettings& s) noexcept;

// ---- events ----------------------------------------------------------------------------------

// Power-up: claim the preferred address (or, when the machine already claims or holds one, the
// same address again: a re-announcement after the profile re-opened the bus).
struct Start {
  friend constexpr bool operator==(const Start&, const Start&) noexcept = default;
};
// A PGN 60928 from another node (or our own echoed); source 254 is a node's cannot-claim.
struct ClaimReceived {
  std::uint8_t source_address = kNullAddress;
  std::uint64_t name = 0;
  friend constexpr bool operator==(const ClaimReceived&, const ClaimReceived&) noexcept = default;
};
// A PGN 59904 asking for 60928, to global (255) or to one address.
struct RequestForAddressClaim {
  std::uint8_t destination = kGlobalAddress;
  friend constexpr bool operator==(const RequestForAddressClaim&,
                                   const RequestForAddressClaim&) noexcept = default;
};
// J1939-81 PGN 65240: the node with `target_name` shall claim `new_address`.
struct CommandedAddress {
  std::uint64_t target_name = 0;
  std::uint8_t new_address = kNullAddress;
  friend constexpr bool operator==(const CommandedAddress&,
                                   const CommandedAddress&) noexcept = default;
};
// Time passed; due at next_wakeup().
struct Tick {
  friend constexpr bool operator==(const Tick&, const Tick&) noexcept = default;
};

using ClaimEvent =
    std::variant<Start, ClaimReceived, RequestForAddressClaim, CommandedAddress, Tick>;

// ---- actions ---------------------------------------------------------------------------------

// Send PGN 60928 with our NAME from `source_address` (to global).
struct SendAddressClaim {
  std::uint8_t source_address = kNullAddress;
  friend constexpr bool operator==(const SendAddressClaim&,
                                   const SendAddressClaim&) noexcept = default;
};
// Send PGN 60928 with our NAME from the null address 254 (to global).
struct SendCannotClaim {
  friend constexpr bool operator==(const SendCannotClaim&,
                                   const SendCannotClaim&) noexcept = default;
};
// The address we may send data from became known, changed or was lost (nullopt): the profile
// persists it (as the next preferred address) and moves or stops its transmissions.
struct AddressChanged {
  std::optional<std::uint8_t> address;
  friend constexpr bool operator==(const AddressChanged&, const AddressChanged&) noexcept = default;
};

using ClaimAction = std::variant<SendAddressClaim, SendCannotClaim, AddressChanged>;
using ClaimActions = std::vector<ClaimAction>;

// ---- state -----------------------------------------------------------------------------------

enum class ClaimState : std::uint8_t {
  idle,          // not started: no frames sent, the table is kept up to date
  claiming,      // a claim sent, waiting 250 ms for a contest
  claimed,       // the claim stood: data may be sent from address()
  cannot_claim,  // lost without a free address (or not AAC): silent but for cannot-claims
};

constexpr std::string_view to_string(ClaimState s) noexcept {
  switch (s) {
    case ClaimState::idle:
      return "idle";
    case ClaimState::claiming:
      return "claiming";
    case ClaimState::claimed:
      return "claimed";
    case ClaimState::cannot_claim:
      return "cannot_claim";
  }
  return "unknown";
}

// For health reporting; they only count up (wrapping after 2^32).
struct ClaimCounters {
  std::uint32_t claims_sent = 0;            // SendAddressClaim actions of every cause
  std::uint32_t contests_won = 0;           // a higher NAME claimed our address and we defended it
  std::uint32_t contests_lost = 0;          // a lower NAME took the address we claimed or held
  std::uint32_t cannot_claim_sent = 0;      // SendCannotClaim actions
  std::uint32_t requests_answered = 0;      // requests for 60928 answered (claim or cannot-claim)
  std::uint32_t commands_accepted = 0;      // CommandedAddress for our NAME that we obeyed
  std::uint32_t commands_refused = 0;       // ... that we refused (settings, state, bad address)
  std::uint32_t duplicate_name_claims = 0;  // our NAME claimed from another address
  friend constexpr bool operator==(const ClaimCounters&, const ClaimCounters&) noexcept = default;
};

class AddressClaimer {
 public:
  explicit AddressClaimer(ClaimSettings settings) noexcept;

  ClaimActions handle(const ClaimEvent& event, ClaimClock::time_point now);

  // When handle(Tick{}) must run next at the latest: the end of the 250 ms of a claim, or a
  // delayed cannot-claim. nullopt: nothing is pending (claimed, idle, silent cannot_claim).
  std::optional<ClaimClock::time_point> next_wakeup() const noexcept;

  ClaimState state() const noexcept { return state_; }
  // The address we may send data from: only once the claim stood uncontested for 250 ms.
  std::optional<std::uint8_t> address() const noexcept {
    return state_ == ClaimState::claimed ? claim_address_ : std::nullopt;
  }
  bool may_send_data() const noexcept { return state_ == ClaimState::claimed; }
  // The address we claim or hold (the source of our claims), usable or not yet.
  std::optional<std::uint8_t> claimed_address() const noexcept { return claim_address_; }

  // The address table: the NAME of the other node whose claim for `address` came last.
  std::optional<std::uint64_t> holder(std::uint8_t address) const noexcept;

  const ClaimCounters& counters() const noexcept { return counters_; }
  const ClaimSettings& settings() const noexcept { return settings_; }

 private:
  void on(const Start& e, ClaimClock::time_point now, ClaimActions& out);
  void on(const ClaimReceived& e, ClaimClock::time_point now, ClaimActions& out);
  void on(const RequestForAddressClaim& e, ClaimClock::time_point now, ClaimActions& out);
  void on(const CommandedAddress& e, ClaimClock::time_point now, ClaimActions& out);
  void on(const Tick& e, ClaimClock::time_point now, ClaimActions& out);

  void run_timers(ClaimClock::time_point now, ClaimActions& out);
  void record(std::uint8_t source_address, std::uint64_t name) noexcept;
  void release(std::uint64_t name) noexcept;
  void lose(std::uint8_t address, ClaimClock::time_point now, ClaimActions& out);
  void drop_usable(ClaimActions& out);
  void begin_claim(std::uint8_t address, ClaimClock::time_point now, ClaimActions& out);
  void send_claim(ClaimActions& out);
  void enter_cannot_claim(ClaimActions& out);
  // The first unoccupied candidate, trying `start`, start+1, ... and wrapping within the range.
  std::optional<std::uint8_t> first_free_from(unsigned start) const noexcept;
  ClaimClock::duration next_cannot_claim_delay() noexcept;

  ClaimSettings settings_;
  ClaimState state_ = ClaimState::idle;
  std::optional<std::uint8_t> claim_address_;
  ClaimClock::time_point claim_deadline_{};
  std::optional<ClaimClock::time_point> cannot_claim_due_;
  std::array<std::optional<std::uint64_t>, kMaxNodeAddress + 1> table_{};
  std::uint64_t rng_state_;
  ClaimCounters counters_;
};

}  // namespace cgw::can::netmgmt
