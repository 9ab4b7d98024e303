#include "calib/reason.hpp"

#include <array>

namespace cgw::calib {

namespace {
constexpr std::array kAllReasons = {
    Reason::too_few_samples, Reason::insufficient_coverage, Reason::field_nearly_parallel_to_axis,
    Reason::not_planar,      Reason::angles_out_of_range,   Reason::not_converged,
    Reason::accel_disagrees, Reason::non_finite_input,
};
}  // namespace

std::string_view to_string(Reason r) noexcept {
  switch (r) {
    case Reason::too_few_samples:
      return "too_few_samples";
    case Reason::insufficient_coverage:
      return "insufficient_coverage";
    case Reason::field_nearly_parallel_to_axis:
      return "field_nearly_parallel_to_axis";
    case Reason::not_planar:
      return "not_planar";
    case Reason::angles_out_of_range:
      return "angles_out_of_range";
    case Reason::not_converged:
      return "not_converged";
    case Reason::accel_disagrees:
      return "accel_disagrees";
    case Reason::non_finite_input:
      return "non_finite_input";
  }
  return "unknown";
}

std::optional<Reason> reason_from_string(std::string_view code) noexcept {
  for (Reason r : kAllReasons) {
    if (to_string(r) == code) return r;
  }
  return std::nullopt;
}

}  // namespace cgw::calib
