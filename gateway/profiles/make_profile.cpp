#include "gateway/profiles/make_profile.hpp"

#include "gateway/profiles/j1939_profile.hpp"
#include "gateway/profiles/native_profile.hpp"
#include "gateway/profiles/nmea2000_profile.hpp"

namespace cgw::gateway::profiles {

std::unique_ptr<NetworkProfile> make_profile(const GatewayConfig& config,
                                             const ProfileContext& context,
                                             Clock::time_point start) {
  switch (config.can.profile) {
    case ProfileKind::nmea2000:
      return std::make_unique<Nmea2000Profile>(config, context, start);
    case ProfileKind::j1939:
      return std::make_unique<J1939Profile>(config, context, start);
    case ProfileKind::native:
      break;
  }
  return std::make_unique<NativeProfile>(config, start);
}

std::string_view kept_state_name(ProfileKind kind) noexcept {
  switch (kind) {
    case ProfileKind::nmea2000:
      return "nmea2000";
    case ProfileKind::j1939:
      return "j1939";
    case ProfileKind::native:
      break;
  }
  return "";
}

}  // namespace cgw::gateway::profiles
