#include "can/bus_state_tracker.hpp"

namespace cgw::can {

std::string_view bus_state_source_name(BusStateSource s) noexcept {
  return s == BusStateSource::interface ? "interface" : "link only";
}

BusState bus_state_of(CanState s) noexcept {
  switch (s) {
    case CanState::error_active:
      return BusState::active;
    case CanState::error_warning:
      return BusState::warning;
    case CanState::error_passive:
      return BusState::passive;
    case CanState::bus_off:
      return BusState::bus_off;
    case CanState::stopped:
    case CanState::sleeping:
      break;
  }
  return BusState::down;
}

void BusStateTracker::on_link(LinkState link) noexcept {
  if (link == LinkState::up && link_ != LinkState::up && controller_) {
    controller_ = CanState::error_active;
  }
  link_ = link;
}

void BusStateTracker::on_interface_state(std::optional<CanState> s) noexcept {
  controller_ = s;
}

BusState BusStateTracker::state() const noexcept {
  if (link_ != LinkState::up) return BusState::down;
  return controller_ ? bus_state_of(*controller_) : BusState::active;
}

}  // namespace cgw::can
