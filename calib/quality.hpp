// The verdict on a calibration result. `good` may be committed as is; `poor` is usable but the
// reasons say what limits it (e.g. a partial swing); `rejected` must not be committed: the
// numbers do not describe the mounting (too little data, degenerate geometry, not a planar swing).
#pragma once

#include <optional>
#include <string_view>

namespace cgw::calib {

enum class Quality { good, poor, rejected };

// Stable lower-case codes used in JSON and on the wire: "good", "poor", "rejected".
std::string_view to_string(Quality q) noexcept;
std::optional<Quality> quality_from_string(std::string_view code) noexcept;

// The worse of two verdicts (rejected > poor > good).
constexpr Quality worst(Quality a, Quality b) noexcept {
  return static_cast<int>(a) > static_cast<int>(b) ? a : b;
}

}  // namespace cgw::calib
