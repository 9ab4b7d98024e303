#include "gateway/profiles/make_profile.hpp"

#include "gateway/profiles/native_profile.hpp"
#include "gateway/profiles/nmea2000_profile.hpp"

namespace cgw::gateway::profiles {

std::unique_ptr<NetworkProfile> make_profile(const GatewayConfig& config,
                                             const ProfileContext& context,
                                             Clock::time_point start) {
  switch (config.can.profile) {
    case ProfileKind::nmea2000:
      return std::make_unique<Nmea2000Profile>(config, context, start);
    case ProfileKind::native:
      break;
  }
  return std::make_unique<NativeProfile>(config, start);
}

std::string_view kept_state_name(ProfileKind kind) noexcept {
  return kind == ProfileKind::nmea2000 ? "nmea2000" : "";
}

}  // namespace cgw::gateway::profiles
