#include "can/netmgmt/address_claimer.hpp"

#include <algorithm>
#include <utility>

namespace cgw::can::netmgmt {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): one 64-bit state, every seed usable, good enough mixing
// that NAMEs differing in one bit give unrelated sequences.
std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  state += 0x9E3779B97F4A7C15u;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
  return z ^ (z >> 31);
}

}  // namespace

std::optional<std::string_view> first_invalid_setting(const ClaimSettings& s) noexcept {
  if (s.preferred_address && *s.preferred_address > kMaxNodeAddress) return "preferred_address";
  if (s.candidates.last > kMaxNodeAddress || s.candidates.first > s.candidates.last) {
    return "candidates";
  }
  return std::nullopt;
}

AddressClaimer::AddressClaimer(ClaimSettings settings) noexcept
    : settings_(settings), rng_state_(settings.name) {}

ClaimActions AddressClaimer::handle(const ClaimEvent& event, ClaimClock::time_point now) {
  ClaimActions out;
  // Deadlines first: a claim whose 250 ms ran out before this event stood uncontested, even when
  // the Tick for it comes late. Then again after the event, for a cannot-claim due at once.
  run_timers(now, out);
  std::visit([&](const auto& e) { on(e, now, out); }, event);
  run_timers(now, out);
  return out;
}

std::optional<ClaimClock::time_point> AddressClaimer::next_wakeup() const noexcept {
  std::optional<ClaimClock::time_point> t = cannot_claim_due_;
  if (state_ == ClaimState::claiming) t = t ? std::min(*t, claim_deadline_) : claim_deadline_;
  return t;
}

std::optional<std::uint64_t> AddressClaimer::holder(std::uint8_t address) const noexcept {
  if (address > kMaxNodeAddress) return std::nullopt;
  return table_[address];
}

// ---- events ----------------------------------------------------------------------------------

void AddressClaimer::on(const Start&, ClaimClock::time_point now, ClaimActions& out) {
  cannot_claim_due_.reset();
  std::optional<std::uint8_t> target = claim_address_;
  if (!target && settings_.preferred_address && *settings_.preferred_address <= kMaxNodeAddress) {
    target = settings_.preferred_address;
  }
  if (!target) target = first_free_from(settings_.candidates.first);
  drop_usable(out);
  if (target) {
    begin_claim(*target, now, out);
  } else {
    enter_cannot_claim(out);
  }
}

void AddressClaimer::on(const ClaimReceived& e, ClaimClock::time_point now, ClaimActions& out) {
  if (e.source_address == kGlobalAddress) return;  // not a source address: a broken frame
  const bool contest = (state_ == ClaimState::claiming || state_ == ClaimState::claimed) &&
                       claim_address_ == e.source_address;
  if (e.name == settings_.name) {
    if (contest) return;  // our own claim, echoed: equal NAMEs have no winner
    if (e.source_address != kNullAddress) ++counters_.duplicate_name_claims;
    record(e.source_address, e.name);  // a second device with our NAME occupies its address
    return;
  }
  if (!contest) {
    record(e.source_address, e.name);
    return;
  }
  if (e.name < settings_.name) {
    record(e.source_address, e.name);  // the winner holds it now
    lose(e.source_address, now, out);
    return;
  }
  // We win: the other node must move, so it no longer holds whatever it held before; it never
  // gets our address in the table.
  release(e.name);
  ++counters_.contests_won;
  send_claim(out);
  if (state_ == ClaimState::claiming) claim_deadline_ = now + kClaimTimeout;
}

void AddressClaimer::on(const RequestForAddressClaim& e, ClaimClock::time_point now,
                        ClaimActions& out) {
  switch (state_) {
    case ClaimState::idle:
      return;  // not on the bus yet: Start will announce us
    case ClaimState::claiming:
    case ClaimState::claimed:
      if (e.destination != kGlobalAddress && e.destination != claim_address_) return;
      ++counters_.requests_answered;
      send_claim(out);
      return;
    case ClaimState::cannot_claim:
      // Only a global request can be meant for a node without an address. One answer pending
      // at a time: a second request before it is sent is answered by the same frame.
      if (e.destination != kGlobalAddress || cannot_claim_due_) return;
      ++counters_.requests_answered;
      cannot_claim_due_ = now + next_cannot_claim_delay();
      return;
  }
}

void AddressClaimer::on(const CommandedAddress& e, ClaimClock::time_point now, ClaimActions& out) {
  if (e.target_name != settings_.name) return;  // for another node
  if (!settings_.accept_commanded_address || state_ == ClaimState::idle ||
      e.new_address > kMaxNodeAddress) {
    ++counters_.commands_refused;
    return;
  }
  ++counters_.commands_accepted;
  cannot_claim_due_.reset();
  if (state_ == ClaimState::claimed && claim_address_ == e.new_address) {
    send_claim(out);  // already there: confirm on the bus, keep sending data
    return;
  }
  drop_usable(out);
  begin_claim(e.new_address, now, out);
}

void AddressClaimer::on(const Tick&, ClaimClock::time_point, ClaimActions&) {
  // Time-driven work is all in run_timers().
}

// ---- helpers ---------------------------------------------------------------------------------

void AddressClaimer::run_timers(ClaimClock::time_point now, ClaimActions& out) {
  if (state_ == ClaimState::claiming && now >= claim_deadline_) {
    state_ = ClaimState::claimed;
    out.emplace_back(AddressChanged{claim_address_});
  }
  if (cannot_claim_due_ && now >= *cannot_claim_due_) {
    cannot_claim_due_.reset();
    if (state_ == ClaimState::cannot_claim) {
      ++counters_.cannot_claim_sent;
      out.emplace_back(SendCannotClaim{});
    }
  }
}

void AddressClaimer::record(std::uint8_t source_address, std::uint64_t name) noexcept {
  release(name);
  if (source_address <= kMaxNodeAddress) table_[source_address] = name;
}

void AddressClaimer::release(std::uint64_t name) noexcept {
  for (auto& entry : table_) {
    if (entry == name) entry.reset();
  }
}

void AddressClaimer::lose(std::uint8_t address, ClaimClock::time_point now, ClaimActions& out) {
  ++counters_.contests_lost;
  drop_usable(out);
  claim_address_.reset();
  const auto next = settings_.arbitrary_address_capable()
                        ? first_free_from(static_cast<unsigned>(address) + 1)
                        : std::nullopt;
  if (next) {
    begin_claim(*next, now, out);
  } else {
    enter_cannot_claim(out);
  }
}

void AddressClaimer::drop_usable(ClaimActions& out) {
  if (state_ == ClaimState::claimed) out.emplace_back(AddressChanged{std::nullopt});
  state_ = ClaimState::idle;  // the caller enters the next state at once
}

void AddressClaimer::begin_claim(std::uint8_t address, ClaimClock::time_point now,
                                 ClaimActions& out) {
  state_ = ClaimState::claiming;
  claim_address_ = address;
  claim_deadline_ = now + kClaimTimeout;
  send_claim(out);
}

void AddressClaimer::send_claim(ClaimActions& out) {
  ++counters_.claims_sent;
  out.emplace_back(SendAddressClaim{*claim_address_});
}

void AddressClaimer::enter_cannot_claim(ClaimActions& out) {
  state_ = ClaimState::cannot_claim;
  claim_address_.reset();
  ++counters_.cannot_claim_sent;
  out.emplace_back(SendCannotClaim{});
}

std::optional<std::uint8_t> AddressClaimer::first_free_from(unsigned start) const noexcept {
  const unsigned first = settings_.candidates.first;
  const unsigned last = std::min<unsigned>(settings_.candidates.last, kMaxNodeAddress);
  if (first > last) return std::nullopt;
  const unsigned n = last - first + 1;
  // An address below the range starts the search at its beginning; one above it wraps there.
  const unsigned offset = start < first || start > last ? 0 : start - first;
  for (unsigned i = 0; i < n; ++i) {
    const auto a = static_cast<std::uint8_t>(first + (offset + i) % n);
    if (!table_[a]) return a;
  }
  return std::nullopt;
}

ClaimClock::duration AddressClaimer::next_cannot_claim_delay() noexcept {
  const auto draw = static_cast<unsigned>(splitmix64(rng_state_) >> 56);  // 0..255
  return draw * kCannotClaimDelayStep;
}

}  // namespace cgw::can::netmgmt
