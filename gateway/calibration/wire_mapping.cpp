#include "gateway/calibration/wire_mapping.hpp"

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

can::Reason to_wire(calib::Reason r) noexcept {
  // No default: -Wswitch (an error here) flags a calib code added without a wire value.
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
    case calib::Reason::not_converged:
      return can::Reason::not_converged;
    case calib::Reason::accel_disagrees:
      return can::Reason::accel_disagrees;
    case calib::Reason::non_finite_input:
      return can::Reason::non_finite_input;
  }
  // Only a value outside calib's enumerators (memory corruption) gets here; None rather than
  // another code's name.
  return can::Reason::none;
}

can::Reason first_wire_reason(std::span<const calib::Reason> reasons) noexcept {
  return reasons.empty() ? can::Reason::none : to_wire(reasons.front());
}

}  // namespace cgw::gateway
