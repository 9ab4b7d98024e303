#include "can/bus_state_tracker.hpp"

namespace cgw::can {

void BusStateTracker::on_error_frame(const ErrorFrameInfo& e) noexcept {
  if (e.state != ControllerState::unchanged) controller_ = e.state;
}

void BusStateTracker::on_frame_transferred() noexcept {
  if (controller_ == ControllerState::bus_off) controller_ = ControllerState::active;
}

void BusStateTracker::on_link(LinkState link) noexcept {
  if (link == LinkState::up && link_ != LinkState::up) controller_ = ControllerState::active;
  link_ = link;
}

BusState BusStateTracker::state() const noexcept {
  if (link_ != LinkState::up) return BusState::down;
  switch (controller_) {
    case ControllerState::warning:
      return BusState::warning;
    case ControllerState::passive:
      return BusState::passive;
    case ControllerState::bus_off:
      return BusState::bus_off;
    case ControllerState::unchanged:
    case ControllerState::active:
      break;
  }
  return BusState::active;
}

}  // namespace cgw::can
