// Chooses the network profile the configuration asks for ([can] profile). The only place that
// knows every profile: the wiring holds a NetworkProfile and never branches on the network.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "gateway/config/gateway_config.hpp"
#include "gateway/profiles/network_profile.hpp"

namespace cgw::gateway::profiles {

struct ProfileContext {
  // The source address kept from the last run (claiming profiles), if any.
  std::optional<std::uint8_t> kept_address;
  // Text from which a NAME's unique number is derived when none is configured (stable across
  // restarts: /etc/machine-id and the serial device).
  std::string stable_identity;
};

std::unique_ptr<NetworkProfile> make_profile(const GatewayConfig& config,
                                             const ProfileContext& context,
                                             Clock::time_point start);

// The file name stem for what the profile keeps (gateway/persistence/address_store.hpp);
// empty for profiles that keep nothing.
std::string_view kept_state_name(ProfileKind kind) noexcept;

}  // namespace cgw::gateway::profiles
