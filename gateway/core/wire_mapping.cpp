#include "gateway/core/wire_mapping.hpp"

namespace cgw::gateway {

can::Quality to_wire(calib::Quality q) noexcept {
  switch (q) {
    case calib::Quality::good:
      return can::Quality::good;
    case calib::Quality::poor:
      return can::Quality::poor;
    case calib::Quality::rejected:
      return can::Quality::rejected;
  }
  return can::Quality::rejected;
}

std::optional<can::Reason> to_wire(calib::Reason r) noexcept {
  switch (r) {
    case calib::Reason::too_few_samples:
      return can::Reason::too_few_samples;
    case calib::Reason::insufficient_coverage:
      return can::Reason::insufficient_coverage;
    case calib::Reason::field_nearly_parallel_to_axis:
      return can::Reason::field_nearly_parallel_to_axis;
    case calib::Reason::not_planar:
      return can::Reason::not_planar;
    case calib::Reason::angles_out_of_range:
      return can::Reason::angles_out_of_range;
    // No wire value in can/protocol_enums.hpp for these (yet): they are skipped in favour of
    // the next reason of the list.
    case calib::Reason::not_converged:
    case calib::Reason::accel_disagrees:
    case calib::Reason::non_finite_input:
      return std::nullopt;
  }
  return std::nullopt;
}

can::Reason first_wire_reason(std::span<const calib::Reason> reasons) noexcept {
  for (calib::Reason r : reasons) {
    if (auto w = to_wire(r)) return *w;
  }
  return can::Reason::none;
}

}  // namespace cgw::gateway
