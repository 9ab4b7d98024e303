#include "calib/quality.hpp"

namespace cgw::calib {

std::string_view to_string(Quality q) noexcept {
  switch (q) {
    case Quality::good:
      return "good";
    case Quality::poor:
      return "poor";
    case Quality::rejected:
      return "rejected";
  }
  return "rejected";
}

std::optional<Quality> quality_from_string(std::string_view code) noexcept {
  for (Quality q : {Quality::good, Quality::poor, Quality::rejected}) {
    if (to_string(q) == code) return q;
  }
  return std::nullopt;
}

}  // namespace cgw::calib
