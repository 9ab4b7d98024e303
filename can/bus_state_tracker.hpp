// The gateway's view of its CAN bus as one BusState value (GatewayHealth.BusState): the
// interface's link (up, administratively down, or gone) combined with the controller's
// fault-confinement state as the interface itself reports it (IFLA_CAN_STATE, read over
// rtnetlink: can/netlink_link_report.hpp). Error frames do not enter here: any local process can
// send one (on vcan, or on can0 with a raw socket), so they are counted and at most make the
// transport ask the interface again (can/transport_core.hpp). An interface that reports no
// controller state (vcan, vxcan) is Active or Down from its link alone. Pure: events in, state
// out.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "can/netlink_link_report.hpp"
#include "can/protocol_enums.hpp"

namespace cgw::can {

enum class LinkState : std::uint8_t {
  up,
  down,  // ENETDOWN: interface administratively down; the socket stays bound
  gone,  // ENODEV/ENXIO: interface unregistered; the socket must be reopened
};

// Where BusState comes from.
enum class BusStateSource : std::uint8_t {
  link_only,  // no controller state known (vcan, vxcan, not answered): Active or Down only
  interface,  // the interface's own controller state (a CAN controller on can-dev)
};
std::string_view bus_state_source_name(BusStateSource s) noexcept;  // "link only", "interface"

// The BusState a controller state means: stopped and sleeping controllers are not on the bus.
BusState bus_state_of(CanState s) noexcept;

class BusStateTracker {
 public:
  // A link that comes back (or a reopened socket) starts error active, as a restarted
  // controller does; the interface is asked again right after (TransportCore).
  void on_link(LinkState link) noexcept;
  // What the interface reported: its controller state, or nullopt when it has none.
  void on_interface_state(std::optional<CanState> s) noexcept;

  BusState state() const noexcept;
  LinkState link() const noexcept { return link_; }
  BusStateSource source() const noexcept {
    return controller_ ? BusStateSource::interface : BusStateSource::link_only;
  }
  std::optional<CanState> controller() const noexcept { return controller_; }

 private:
  LinkState link_ = LinkState::up;
  std::optional<CanState> controller_;
};

}  // namespace cgw::can
