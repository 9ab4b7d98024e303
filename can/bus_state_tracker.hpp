// The gateway's view of its CAN bus as one BusState value (GatewayHealth.BusState): the
// interface's link (up, administratively down, or gone) combined with the controller's
// fault-confinement state from error frames (can/error_frame.hpp). Pure: events in, state out.
#pragma once

#include <cstdint>

#include "can/error_frame.hpp"
#include "can/protocol_enums.hpp"

namespace cgw::can {

enum class LinkState : std::uint8_t {
  up,
  down,  // ENETDOWN: interface administratively down; the socket stays bound
  gone,  // ENODEV/ENXIO: interface unregistered; the socket must be reopened
};

class BusStateTracker {
 public:
  void on_error_frame(const ErrorFrameInfo& e) noexcept;
  // A frame was sent or received: a controller that was bus-off has evidently recovered (its
  // "restarted" error frame may have been lost in an RX overflow).
  void on_frame_transferred() noexcept;
  // A link that comes back (or a reopened socket) starts error active, as a restarted controller.
  void on_link(LinkState link) noexcept;

  BusState state() const noexcept;
  LinkState link() const noexcept { return link_; }
  ControllerState controller() const noexcept { return controller_; }

 private:
  LinkState link_ = LinkState::up;
  ControllerState controller_ = ControllerState::active;
};

}  // namespace cgw::can
