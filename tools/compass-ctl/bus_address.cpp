#include "tools/compass-ctl/bus_address.hpp"

#include <algorithm>
#include <chrono>

#include "can/nmea2000/standard_pgns.hpp"

namespace cgw::ctl {

namespace {

namespace n2k = can::n2k;
namespace nm = can::netmgmt;

nm::ClaimClock::time_point at(double now_s) {
  return nm::ClaimClock::time_point{} +
         std::chrono::duration_cast<nm::ClaimClock::duration>(std::chrono::duration<double>(now_s));
}

}  // namespace

std::optional<ClaimSeen> claim_in(const can_frame& f) noexcept {
  const auto c = n2k::decode<n2k::IsoAddressClaim>(f);
  if (!c) return std::nullopt;
  return ClaimSeen{c->id.source, c->message.name};
}

std::optional<std::uint8_t> claim_request_in(const can_frame& f) noexcept {
  if ((f.can_id & CAN_RTR_FLAG) != 0) return std::nullopt;
  const auto r = n2k::decode<n2k::IsoRequest>(f);
  if (!r || r->message.pgn != nm::kPgnAddressClaim) return std::nullopt;
  return r->id.destination;
}

can_frame request_frame(std::uint32_t pgn, std::uint8_t source, std::uint8_t destination) noexcept {
  return n2k::encode(n2k::IsoRequest{pgn}, n2k::N2kRoute{source, destination, std::nullopt});
}

bool is_gateway_name(std::uint64_t name, const NetworkRules& r) noexcept {
  const nm::IsoName n = nm::unpack(name);
  return n.manufacturer_code == r.manufacturer_code && n.function == r.gateway_function &&
         (!r.gateway_vehicle_system || n.vehicle_system == *r.gateway_vehicle_system);
}

std::vector<ClaimSeen> gateways_among(std::span<const ClaimSeen> claims, const NetworkRules& r) {
  std::vector<ClaimSeen> out;
  for (const auto& c : claims) {
    if (!is_gateway_name(c.name, r)) continue;
    const auto same =
        std::find_if(out.begin(), out.end(), [&](const ClaimSeen& o) { return o.name == c.name; });
    if (same != out.end()) out.erase(same);
    if (c.address <= nm::kMaxNodeAddress) out.push_back(c);
  }
  return out;
}

std::uint64_t tool_name(const NetworkRules& r, std::uint32_t seed) noexcept {
  nm::IsoName n;
  n.identity_number = seed & nm::kIdentityNumberMask;
  n.manufacturer_code = r.manufacturer_code;
  n.function = r.tool_function;
  n.vehicle_system = r.tool_vehicle_system;
  n.industry_group = r.industry_group;
  n.arbitrary_address_capable = true;
  return nm::pack(n);
}

ToolClaim::ToolClaim(const NetworkRules& r, std::uint64_t name, std::uint8_t preferred_address)
    : claimer_(nm::ClaimSettings{name, preferred_address, r.tool_candidates, false}) {}

void ToolClaim::learn(const ClaimSeen& c, double now_s) {
  claimer_.handle(nm::ClaimReceived{c.address, c.name}, at(now_s));  // idle: no actions
}

std::vector<can_frame> ToolClaim::start(double now_s) {
  return frames_of(claimer_.handle(nm::Start{}, at(now_s)));
}

std::vector<can_frame> ToolClaim::on_frame(const can_frame& f, double now_s) {
  if (const auto c = claim_in(f)) {
    return frames_of(claimer_.handle(nm::ClaimReceived{c->address, c->name}, at(now_s)));
  }
  if (const auto d = claim_request_in(f)) {
    return frames_of(claimer_.handle(nm::RequestForAddressClaim{*d}, at(now_s)));
  }
  return {};
}

std::vector<can_frame> ToolClaim::on_tick(double now_s) {
  return frames_of(claimer_.handle(nm::Tick{}, at(now_s)));
}

std::optional<double> ToolClaim::next_wakeup_s() const noexcept {
  const auto w = claimer_.next_wakeup();
  if (!w) return std::nullopt;
  return std::chrono::duration<double>(w->time_since_epoch()).count();
}

std::vector<can_frame> ToolClaim::frames_of(const nm::ClaimActions& actions) const {
  std::vector<can_frame> out;
  const n2k::IsoAddressClaim claim{claimer_.settings().name};
  for (const auto& a : actions) {
    if (const auto* s = std::get_if<nm::SendAddressClaim>(&a)) {
      out.push_back(
          n2k::encode(claim, n2k::N2kRoute{s->source_address, nm::kGlobalAddress, std::nullopt}));
    } else if (std::holds_alternative<nm::SendCannotClaim>(a)) {
      out.push_back(
          n2k::encode(claim, n2k::N2kRoute{nm::kNullAddress, nm::kGlobalAddress, std::nullopt}));
    }
  }
  return out;
}

}  // namespace cgw::ctl
