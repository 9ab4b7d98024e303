// The address-claim state machine with `now` injected: the 250 ms rule to the nanosecond, lost
// and won contests while claiming and while holding, self-configuration through the address
// table (occupied, released, wrapping, all full), non-AAC nodes, restart with a persisted
// address, requests in every state, the delayed cannot-claim, commanded addresses, duplicate
// NAMEs, and the counters.
// Suites are named netmgmt_* so that `ctest -R netmgmt` selects this module (ctest matches the
// gtest names, case-sensitively).
#include "can/netmgmt/address_claimer.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace cgw::can::netmgmt {
namespace {

using namespace std::chrono_literals;

const ClaimClock::time_point kT0{std::chrono::hours(1000)};

// The research doc's NAME (unique 12345, AAC): ours. Lower/higher differ in the unique number.
constexpr std::uint64_t kOurs = 0xC0788C00FFC03039u;
constexpr std::uint64_t kLower = kOurs - 1;
constexpr std::uint64_t kHigher = kOurs + 1;
constexpr std::uint64_t kNotAac = kOurs & ~(1ull << 63);

ClaimSettings settings(std::optional<std::uint8_t> preferred = 35, std::uint64_t name = kOurs) {
  ClaimSettings s;
  s.name = name;
  s.preferred_address = preferred;
  return s;
}

// A distinct NAME for filling the table, higher than ours (they never take our address).
std::uint64_t other(unsigned i) {
  return kOurs + 0x1000 + i;
}

ClaimActions claim(std::uint8_t a) {
  return {SendAddressClaim{a}};
}

// A started claimer whose claim of `preferred` stood: claimed at kT0 + 250 ms.
AddressClaimer claimed_at(std::uint8_t preferred, ClaimSettings s = settings()) {
  s.preferred_address = preferred;
  AddressClaimer c(s);
  c.handle(Start{}, kT0);
  c.handle(Tick{}, kT0 + kClaimTimeout);
  EXPECT_EQ(c.address(), preferred);
  return c;
}

TEST(netmgmt_AddressClaimer, IdleUntilStarted) {
  AddressClaimer c(settings());
  EXPECT_EQ(c.state(), ClaimState::idle);
  EXPECT_EQ(c.address(), std::nullopt);
  EXPECT_FALSE(c.may_send_data());
  EXPECT_EQ(c.next_wakeup(), std::nullopt);
  EXPECT_TRUE(c.handle(Tick{}, kT0 + 1h).empty());
}

TEST(netmgmt_AddressClaimer, UncontestedClaimBecomesUsableExactlyAt250ms) {
  AddressClaimer c(settings(35));
  EXPECT_EQ(c.handle(Start{}, kT0), claim(35));
  EXPECT_EQ(c.state(), ClaimState::claiming);
  EXPECT_EQ(c.claimed_address(), 35);
  EXPECT_EQ(c.address(), std::nullopt);
  EXPECT_EQ(c.next_wakeup(), kT0 + 250ms);

  EXPECT_TRUE(c.handle(Tick{}, kT0 + 250ms - 1ns).empty());
  EXPECT_FALSE(c.may_send_data());
  EXPECT_EQ(c.address(), std::nullopt);

  EXPECT_EQ(c.handle(Tick{}, kT0 + 250ms), ClaimActions{AddressChanged{35}});
  EXPECT_EQ(c.state(), ClaimState::claimed);
  EXPECT_EQ(c.address(), 35);
  EXPECT_TRUE(c.may_send_data());
  EXPECT_EQ(c.next_wakeup(), std::nullopt);
  EXPECT_TRUE(c.handle(Tick{}, kT0 + 10s).empty());  // announced once
}

TEST(netmgmt_AddressClaimer, ALateTickStillSeesTheClaimStandBeforeTheEvent) {
  // The 250 ms ran out before a claim arrived that the Asio layer delivers late: the claim stood,
  // and the contest is one against a held address (here won).
  AddressClaimer c(settings(35));
  c.handle(Start{}, kT0);
  const auto out = c.handle(ClaimReceived{35, kHigher}, kT0 + 300ms);
  EXPECT_EQ(out, (ClaimActions{AddressChanged{35}, SendAddressClaim{35}}));
  EXPECT_EQ(c.address(), 35);
}

TEST(netmgmt_AddressClaimer, LowerNameTakesClaimingAddressWeMoveToNextFree) {
  AddressClaimer c(settings(35));
  c.handle(Start{}, kT0);
  c.handle(ClaimReceived{36, other(1)}, kT0 + 10ms);  // 36 is taken: the search skips it
  EXPECT_EQ(c.handle(ClaimReceived{35, kLower}, kT0 + 100ms), claim(37));
  EXPECT_EQ(c.state(), ClaimState::claiming);
  EXPECT_EQ(c.holder(35), kLower);
  EXPECT_EQ(c.next_wakeup(), kT0 + 350ms);
  EXPECT_TRUE(c.handle(Tick{}, kT0 + 350ms - 1ns).empty());
  EXPECT_EQ(c.handle(Tick{}, kT0 + 350ms), ClaimActions{AddressChanged{37}});
  EXPECT_EQ(c.address(), 37);
  EXPECT_EQ(c.counters().contests_lost, 1u);
}

TEST(netmgmt_AddressClaimer, LowerNameTakesHeldAddressDataStopsUntil250msAfterTheNewClaim) {
  AddressClaimer c = claimed_at(35);
  const auto t = kT0 + 5s;
  EXPECT_EQ(c.handle(ClaimReceived{35, kLower}, t),
            (ClaimActions{AddressChanged{std::nullopt}, SendAddressClaim{36}}));
  EXPECT_FALSE(c.may_send_data());
  EXPECT_EQ(c.address(), std::nullopt);
  EXPECT_TRUE(c.handle(Tick{}, t + 249ms).empty());
  EXPECT_EQ(c.handle(Tick{}, t + 250ms), ClaimActions{AddressChanged{36}});
  EXPECT_TRUE(c.may_send_data());
}

TEST(netmgmt_AddressClaimer, HigherNameLosesAndWeResendOurClaim) {
  AddressClaimer c = claimed_at(35);
  EXPECT_EQ(c.handle(ClaimReceived{35, kHigher}, kT0 + 1s), claim(35));
  EXPECT_EQ(c.state(), ClaimState::claimed);  // data never stop
  EXPECT_EQ(c.address(), 35);
  EXPECT_EQ(c.holder(35), std::nullopt);  // the loser must move: it does not hold 35
  EXPECT_EQ(c.counters().contests_won, 1u);
  EXPECT_EQ(c.next_wakeup(), std::nullopt);
}

TEST(netmgmt_AddressClaimer, SecondContestWhileClaimingRestartsThe250ms) {
  AddressClaimer c(settings(35));
  c.handle(Start{}, kT0);
  EXPECT_EQ(c.handle(ClaimReceived{35, kHigher}, kT0 + 200ms), claim(35));
  EXPECT_EQ(c.next_wakeup(), kT0 + 450ms);
  EXPECT_TRUE(c.handle(Tick{}, kT0 + 250ms).empty());
  EXPECT_EQ(c.address(), std::nullopt);
  EXPECT_EQ(c.handle(ClaimReceived{35, kHigher + 1}, kT0 + 400ms), claim(35));
  EXPECT_TRUE(c.handle(Tick{}, kT0 + 650ms - 1ns).empty());
  EXPECT_EQ(c.handle(Tick{}, kT0 + 650ms), ClaimActions{AddressChanged{35}});
  EXPECT_EQ(c.counters().contests_won, 2u);
}

TEST(netmgmt_AddressClaimer, LosingTwiceWhileClaimingMovesTwice) {
  AddressClaimer c(settings(35));
  c.handle(Start{}, kT0);
  EXPECT_EQ(c.handle(ClaimReceived{35, kLower}, kT0 + 100ms), claim(36));
  EXPECT_EQ(c.handle(ClaimReceived{36, kLower - 1}, kT0 + 200ms), claim(37));
  EXPECT_EQ(c.holder(35), kLower);
  EXPECT_EQ(c.holder(36), kLower - 1);
  EXPECT_EQ(c.handle(Tick{}, kT0 + 450ms), ClaimActions{AddressChanged{37}});
}

TEST(netmgmt_AddressClaimer, SearchWrapsWithinTheCandidateRange) {
  AddressClaimer c = claimed_at(252);
  c.handle(ClaimReceived{0, other(0)}, kT0 + 1s);
  c.handle(ClaimReceived{1, other(1)}, kT0 + 1s);
  // 253 is a node address but not an NMEA 2000 candidate: the search wraps to 0, skips 0 and 1.
  EXPECT_EQ(c.handle(ClaimReceived{252, kLower}, kT0 + 2s),
            (ClaimActions{AddressChanged{std::nullopt}, SendAddressClaim{2}}));
}

TEST(netmgmt_AddressClaimer, AllCandidatesOccupiedCannotClaimAndNoData) {
  AddressClaimer c = claimed_at(10);
  for (unsigned a = 0; a <= 252; ++a) {
    if (a != 10) c.handle(ClaimReceived{static_cast<std::uint8_t>(a), other(a)}, kT0 + 1s);
  }
  EXPECT_EQ(c.address(), 10);
  EXPECT_EQ(c.handle(ClaimReceived{10, kLower}, kT0 + 2s),
            (ClaimActions{AddressChanged{std::nullopt}, SendCannotClaim{}}));
  EXPECT_EQ(c.state(), ClaimState::cannot_claim);
  EXPECT_EQ(c.address(), std::nullopt);
  EXPECT_EQ(c.claimed_address(), std::nullopt);
  EXPECT_FALSE(c.may_send_data());
  EXPECT_EQ(c.next_wakeup(), std::nullopt);
  EXPECT_TRUE(c.handle(Tick{}, kT0 + 1h).empty());  // stays silent
  // An address freed later does not bring us back by itself: J1939-81 leaves a node that
  // could not claim without an address until it is restarted or commanded.
  c.handle(ClaimReceived{kNullAddress, other(100)}, kT0 + 3s);
  EXPECT_EQ(c.holder(100), std::nullopt);
  EXPECT_EQ(c.state(), ClaimState::cannot_claim);
  EXPECT_EQ(c.counters().cannot_claim_sent, 1u);
}

TEST(netmgmt_AddressClaimer, OneFreeCandidateIsFound) {
  AddressClaimer c = claimed_at(10);
  for (unsigned a = 0; a <= 252; ++a) {
    if (a != 10 && a != 7) c.handle(ClaimReceived{static_cast<std::uint8_t>(a), other(a)}, kT0);
  }
  EXPECT_EQ(c.handle(ClaimReceived{10, kLower}, kT0 + 2s),
            (ClaimActions{AddressChanged{std::nullopt}, SendAddressClaim{7}}));
}

TEST(netmgmt_AddressClaimer, NotArbitraryAddressCapableLoserCannotClaim) {
  AddressClaimer c(settings(35, kNotAac));
  EXPECT_FALSE(c.settings().arbitrary_address_capable());
  c.handle(Start{}, kT0);
  // kNotAac < kOurs-like NAMEs; a lower NAME still is one with bit 63 clear and a smaller rest.
  EXPECT_EQ(c.handle(ClaimReceived{35, kNotAac - 1}, kT0 + 100ms), ClaimActions{SendCannotClaim{}});
  EXPECT_EQ(c.state(), ClaimState::cannot_claim);
  EXPECT_EQ(c.next_wakeup(), std::nullopt);
}

TEST(netmgmt_AddressClaimer, RestartWithPersistedAddressClaimsItFirst) {
  // The profile persisted 77 from AddressChanged and builds the next run's claimer with it.
  ClaimSettings s = settings(77);
  AddressClaimer c(s);
  EXPECT_EQ(c.handle(Start{}, kT0), claim(77));
  EXPECT_EQ(c.handle(Tick{}, kT0 + 250ms), ClaimActions{AddressChanged{77}});
}

TEST(netmgmt_AddressClaimer, NoPreferredAddressTakesTheFirstFreeCandidate) {
  AddressClaimer c(settings(std::nullopt));
  c.handle(ClaimReceived{0, other(0)}, kT0);  // heard while idle: the table is kept
  EXPECT_EQ(c.handle(Start{}, kT0 + 1ms), claim(1));
}

TEST(netmgmt_AddressClaimer, J1939PreferredOutsideTheSelfConfigurableRange) {
  ClaimSettings s = settings(28);
  s.candidates = kJ1939SelfConfigurable;
  AddressClaimer c(s);
  EXPECT_EQ(c.handle(Start{}, kT0), claim(28));  // the preferred address need not be a candidate
  c.handle(ClaimReceived{128, other(128)}, kT0 + 10ms);
  EXPECT_EQ(c.handle(ClaimReceived{28, kLower}, kT0 + 20ms), claim(129));
  // Losing at the top of the range wraps to its bottom, not to 248..253.
  EXPECT_EQ(c.handle(ClaimReceived{129, kLower - 1}, kT0 + 30ms), claim(130));
  AddressClaimer d = claimed_at(247, s);
  EXPECT_EQ(d.handle(ClaimReceived{247, kLower}, kT0 + 1s),
            (ClaimActions{AddressChanged{std::nullopt}, SendAddressClaim{128}}));
}

TEST(netmgmt_AddressClaimer, StartWhileClaimedReannouncesTheSameAddress) {
  AddressClaimer c = claimed_at(35);
  c.handle(ClaimReceived{35, kLower}, kT0 + 1s);  // moved to 36
  c.handle(Tick{}, kT0 + 2s);
  ASSERT_EQ(c.address(), 36);
  // The profile re-opened the bus: announce 36 again (not the preferred 35, which is taken).
  EXPECT_EQ(c.handle(Start{}, kT0 + 3s),
            (ClaimActions{AddressChanged{std::nullopt}, SendAddressClaim{36}}));
  EXPECT_EQ(c.handle(Tick{}, kT0 + 3s + 250ms), ClaimActions{AddressChanged{36}});
}

TEST(netmgmt_AddressClaimer, StartAfterCannotClaimTriesThePreferredAddressAgain) {
  AddressClaimer c(settings(35, kNotAac));
  c.handle(Start{}, kT0);
  c.handle(ClaimReceived{35, kNotAac - 1}, kT0 + 1ms);
  ASSERT_EQ(c.state(), ClaimState::cannot_claim);
  EXPECT_EQ(c.handle(Start{}, kT0 + 10s), claim(35));
}

// ---- requests --------------------------------------------------------------------------------

TEST(netmgmt_AddressClaimer, RequestWhileIdleIsIgnored) {
  AddressClaimer c(settings());
  EXPECT_TRUE(c.handle(RequestForAddressClaim{kGlobalAddress}, kT0).empty());
  EXPECT_TRUE(c.handle(RequestForAddressClaim{35}, kT0).empty());
}

TEST(netmgmt_AddressClaimer, RequestWhileClaimingIsAnsweredWithoutRestartingThe250ms) {
  AddressClaimer c(settings(35));
  c.handle(Start{}, kT0);
  EXPECT_EQ(c.handle(RequestForAddressClaim{kGlobalAddress}, kT0 + 100ms), claim(35));
  EXPECT_EQ(c.handle(RequestForAddressClaim{35}, kT0 + 110ms), claim(35));
  EXPECT_TRUE(c.handle(RequestForAddressClaim{36}, kT0 + 120ms).empty());
  EXPECT_EQ(c.next_wakeup(), kT0 + 250ms);
}

TEST(netmgmt_AddressClaimer, RequestWhenClaimedIsAnswered) {
  AddressClaimer c = claimed_at(35);
  EXPECT_EQ(c.handle(RequestForAddressClaim{kGlobalAddress}, kT0 + 1s), claim(35));
  EXPECT_EQ(c.handle(RequestForAddressClaim{35}, kT0 + 1s), claim(35));
  EXPECT_TRUE(c.handle(RequestForAddressClaim{36}, kT0 + 1s).empty());
  EXPECT_TRUE(c.handle(RequestForAddressClaim{kNullAddress}, kT0 + 1s).empty());
  EXPECT_EQ(c.counters().requests_answered, 2u);
  EXPECT_TRUE(c.may_send_data());
}

AddressClaimer cannot_claim(std::uint64_t name = kNotAac) {
  AddressClaimer c(settings(35, name));
  c.handle(Start{}, kT0);
  c.handle(ClaimReceived{35, 0}, kT0 + 1ms);  // NAME 0 beats everybody
  EXPECT_EQ(c.state(), ClaimState::cannot_claim);
  return c;
}

TEST(netmgmt_AddressClaimer, RequestWhenCannotClaimIsAnsweredAfterThePseudoRandomDelay) {
  AddressClaimer c = cannot_claim();
  const auto t = kT0 + 1s;
  const auto out = c.handle(RequestForAddressClaim{kGlobalAddress}, t);
  ASSERT_TRUE(c.next_wakeup() || out == ClaimActions{SendCannotClaim{}});
  if (c.next_wakeup()) {
    const auto due = *c.next_wakeup();
    EXPECT_TRUE(out.empty());
    EXPECT_GE(due, t);
    EXPECT_LE(due, t + kMaxCannotClaimDelay);
    // A second request before the answer is served by the same answer.
    EXPECT_TRUE(c.handle(RequestForAddressClaim{kGlobalAddress}, t).empty());
    EXPECT_EQ(c.next_wakeup(), due);
    if (due > t) {
      EXPECT_TRUE(c.handle(Tick{}, due - 1ns).empty());
    }
    EXPECT_EQ(c.handle(Tick{}, due), ClaimActions{SendCannotClaim{}});
  }
  EXPECT_EQ(c.next_wakeup(), std::nullopt);
  // A request to some address is not for a node without one.
  EXPECT_TRUE(c.handle(RequestForAddressClaim{35}, t + 1s).empty());
  EXPECT_EQ(c.next_wakeup(), std::nullopt);
}

// Drives `n` requests through a cannot-claim node and returns the delays it chose.
std::vector<ClaimClock::duration> cannot_claim_delays(std::uint64_t name, int n) {
  AddressClaimer c = cannot_claim(name);
  std::vector<ClaimClock::duration> delays;
  auto t = kT0 + 1s;
  for (int i = 0; i < n; ++i) {
    const auto out = c.handle(RequestForAddressClaim{kGlobalAddress}, t);
    if (!out.empty()) {
      EXPECT_EQ(out, ClaimActions{SendCannotClaim{}});
      delays.push_back(0ns);
    } else {
      const auto due = c.next_wakeup().value();
      delays.push_back(due - t);
      EXPECT_EQ(c.handle(Tick{}, due), ClaimActions{SendCannotClaim{}});
    }
    t += 1s;
  }
  return delays;
}

TEST(netmgmt_AddressClaimer, CannotClaimDelayBounds) {
  const auto delays = cannot_claim_delays(kNotAac, 5000);
  std::set<ClaimClock::duration> distinct;
  for (const auto d : delays) {
    ASSERT_GE(d, 0ns);
    ASSERT_LE(d, 153ms);
    ASSERT_EQ(d % kCannotClaimDelayStep, 0ns) << "a multiple of 0.6 ms";
    distinct.insert(d);
  }
  EXPECT_EQ(distinct.size(), 256u);  // every step 0..255 shows up in 5000 draws
  EXPECT_EQ(*distinct.begin(), 0ns);
  EXPECT_EQ(*distinct.rbegin(), 153ms);
  // Deterministic for one NAME, different for another.
  EXPECT_EQ(cannot_claim_delays(kNotAac, 20), std::vector(delays.begin(), delays.begin() + 20));
  EXPECT_NE(cannot_claim_delays(kNotAac + 1, 20), std::vector(delays.begin(), delays.begin() + 20));
}

TEST(netmgmt_AddressClaimer, ImmediateCannotClaimWhenLosingIsNotDelayed) {
  AddressClaimer c(settings(35, kNotAac));
  c.handle(Start{}, kT0);
  EXPECT_EQ(c.handle(ClaimReceived{35, 0}, kT0 + 1ms), ClaimActions{SendCannotClaim{}});
}

// ---- commanded address -----------------------------------------------------------------------

TEST(netmgmt_AddressClaimer, CommandedAddressAcceptedWhenSettingsAllow) {
  ClaimSettings s = settings(35);
  s.accept_commanded_address = true;
  AddressClaimer c = claimed_at(35, s);
  EXPECT_EQ(c.handle(CommandedAddress{kOurs, 140}, kT0 + 1s),
            (ClaimActions{AddressChanged{std::nullopt}, SendAddressClaim{140}}));
  EXPECT_EQ(c.state(), ClaimState::claiming);
  EXPECT_EQ(c.handle(Tick{}, kT0 + 1s + 250ms), ClaimActions{AddressChanged{140}});
  // To the address we hold already: confirm it, data go on.
  EXPECT_EQ(c.handle(CommandedAddress{kOurs, 140}, kT0 + 2s), claim(140));
  EXPECT_TRUE(c.may_send_data());
  EXPECT_EQ(c.counters().commands_accepted, 2u);
}

TEST(netmgmt_AddressClaimer, CommandedAddressBringsACannotClaimNodeBack) {
  ClaimSettings s = settings(35, kNotAac);
  s.accept_commanded_address = true;
  AddressClaimer c(s);
  c.handle(Start{}, kT0);
  c.handle(ClaimReceived{35, 0}, kT0 + 1ms);
  c.handle(RequestForAddressClaim{kGlobalAddress}, kT0 + 2ms);  // a cannot-claim may be pending
  EXPECT_EQ(c.handle(CommandedAddress{kNotAac, 200}, kT0 + 3ms), claim(200));
  EXPECT_EQ(c.next_wakeup(), kT0 + 3ms + 250ms);  // the pending cannot-claim is dropped
  EXPECT_EQ(c.handle(Tick{}, kT0 + 3ms + 250ms), ClaimActions{AddressChanged{200}});
}

TEST(netmgmt_AddressClaimer, CommandedAddressRefusedBySettingsStateOrAddress) {
  AddressClaimer c = claimed_at(35);  // accept_commanded_address = false
  EXPECT_TRUE(c.handle(CommandedAddress{kOurs, 140}, kT0 + 1s).empty());
  EXPECT_EQ(c.address(), 35);
  EXPECT_EQ(c.counters().commands_refused, 1u);

  ClaimSettings s = settings(35);
  s.accept_commanded_address = true;
  AddressClaimer a = claimed_at(35, s);
  EXPECT_TRUE(a.handle(CommandedAddress{kHigher, 140}, kT0 + 1s).empty());  // another node's
  EXPECT_EQ(a.counters().commands_refused, 0u);
  EXPECT_TRUE(a.handle(CommandedAddress{kOurs, kNullAddress}, kT0 + 1s).empty());
  EXPECT_TRUE(a.handle(CommandedAddress{kOurs, kGlobalAddress}, kT0 + 1s).empty());
  EXPECT_EQ(a.counters().commands_refused, 2u);
  EXPECT_EQ(a.address(), 35);

  AddressClaimer b(s);  // not started
  EXPECT_TRUE(b.handle(CommandedAddress{kOurs, 140}, kT0).empty());
  EXPECT_EQ(b.state(), ClaimState::idle);
}

// ---- the address table -----------------------------------------------------------------------

TEST(netmgmt_AddressClaimer, AddressTableReleasesTheOldAddressOfANameThatMoves) {
  AddressClaimer c = claimed_at(35);
  c.handle(ClaimReceived{36, other(1)}, kT0 + 1s);
  c.handle(ClaimReceived{37, other(2)}, kT0 + 1s);
  EXPECT_EQ(c.holder(36), other(1));
  // other(1) moves to 100 (it lost 36 elsewhere or was commanded): 36 is free again.
  c.handle(ClaimReceived{100, other(1)}, kT0 + 2s);
  EXPECT_EQ(c.holder(36), std::nullopt);
  EXPECT_EQ(c.holder(100), other(1));
  EXPECT_EQ(c.handle(ClaimReceived{35, kLower}, kT0 + 3s),
            (ClaimActions{AddressChanged{std::nullopt}, SendAddressClaim{36}}));
}

TEST(netmgmt_AddressClaimer, ANodesCannotClaimReleasesItsAddress) {
  AddressClaimer c = claimed_at(35);
  c.handle(ClaimReceived{36, other(1)}, kT0 + 1s);
  c.handle(ClaimReceived{kNullAddress, other(1)}, kT0 + 2s);
  EXPECT_EQ(c.holder(36), std::nullopt);
  EXPECT_EQ(c.holder(kNullAddress), std::nullopt);
}

TEST(netmgmt_AddressClaimer, TheLastClaimForAnAddressNamesItsHolder) {
  AddressClaimer c = claimed_at(35);
  c.handle(ClaimReceived{50, other(1)}, kT0 + 1s);
  c.handle(ClaimReceived{50, other(2)}, kT0 + 1s);  // a contest between two others
  EXPECT_EQ(c.holder(50), other(2));
  c.handle(ClaimReceived{50, other(1)}, kT0 + 1s);  // ... that other(1) won by defending
  EXPECT_EQ(c.holder(50), other(1));
  c.handle(ClaimReceived{kGlobalAddress, other(3)}, kT0 + 1s);  // not a source: ignored
  EXPECT_EQ(c.holder(kGlobalAddress), std::nullopt);
}

TEST(netmgmt_AddressClaimer, OwnClaimEchoedIsIgnored) {
  AddressClaimer c(settings(35));
  c.handle(Start{}, kT0);
  EXPECT_TRUE(c.handle(ClaimReceived{35, kOurs}, kT0 + 1ms).empty());
  EXPECT_EQ(c.next_wakeup(), kT0 + 250ms);  // an echo is no contest
  EXPECT_EQ(c.holder(35), std::nullopt);
  EXPECT_EQ(c.counters().duplicate_name_claims, 0u);
}

TEST(netmgmt_AddressClaimer, DuplicateNameFromAnotherAddressIsCountedAndOccupiesIt) {
  AddressClaimer c = claimed_at(35);
  EXPECT_TRUE(c.handle(ClaimReceived{36, kOurs}, kT0 + 1s).empty());
  EXPECT_EQ(c.address(), 35);  // we keep ours
  EXPECT_EQ(c.holder(36), kOurs);
  EXPECT_EQ(c.counters().duplicate_name_claims, 1u);
  EXPECT_EQ(c.handle(ClaimReceived{35, kLower}, kT0 + 2s),
            (ClaimActions{AddressChanged{std::nullopt}, SendAddressClaim{37}}));
}

TEST(netmgmt_AddressClaimer, CountersRecordTheHistory) {
  AddressClaimer c = claimed_at(35);                           // claim 1
  c.handle(ClaimReceived{35, kHigher}, kT0 + 1s);              // claim 2, won
  c.handle(RequestForAddressClaim{kGlobalAddress}, kT0 + 1s);  // claim 3
  c.handle(ClaimReceived{35, kLower}, kT0 + 2s);               // lost, claim 4 at 36
  ClaimCounters expected;
  expected.claims_sent = 4;
  expected.contests_won = 1;
  expected.contests_lost = 1;
  expected.requests_answered = 1;
  EXPECT_EQ(c.counters(), expected);
}

TEST(netmgmt_AddressClaimer, SettingsValidation) {
  ClaimSettings s = settings(35);
  EXPECT_EQ(first_invalid_setting(s), std::nullopt);
  s.preferred_address = 254;
  EXPECT_EQ(first_invalid_setting(s), "preferred_address");
  s = settings(35);
  s.candidates = {10, 9};
  EXPECT_EQ(first_invalid_setting(s), "candidates");
  s.candidates = {0, 254};
  EXPECT_EQ(first_invalid_setting(s), "candidates");
  s.candidates = kJ1939SelfConfigurable;
  EXPECT_EQ(first_invalid_setting(s), std::nullopt);
  EXPECT_EQ(to_string(ClaimState::cannot_claim), "cannot_claim");
}

}  // namespace
}  // namespace cgw::can::netmgmt
