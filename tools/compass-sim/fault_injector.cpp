#include "tools/compass-sim/fault_injector.hpp"

#include <cmath>
#include <string_view>

namespace cgw::sim {

FaultInjector::FaultInjector(FaultOptions options, std::uint64_t seed)
    : options_(std::move(options)), rng_(seed ^ 0x9E3779B97F4A7C15ULL) {}

bool FaultInjector::chance(double p) {
  if (p <= 0.0) return false;
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p;
}

bool FaultInjector::in_dropout(double t_s) const noexcept {
  for (const Dropout& d : options_.dropouts) {
    if (t_s >= d.start_s && t_s < d.start_s + d.duration_s) return true;
  }
  return false;
}

bool FaultInjector::drop_line() {
  return chance(options_.drop_probability);
}

std::string FaultInjector::garbage(double dt_s) {
  if (options_.garbage_bytes_per_s <= 0.0) return {};
  garbage_debt_ += options_.garbage_bytes_per_s * dt_s;
  const double whole = std::floor(garbage_debt_);
  if (whole < 1.0) return {};
  garbage_debt_ -= whole;
  std::uniform_int_distribution<int> byte(0, 255);
  std::string out;
  const auto n = static_cast<std::size_t>(whole);
  out.reserve(n + 2);
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(static_cast<char>(byte(rng_)));
  out += "\r\n";
  return out;
}

bool FaultInjector::corrupt_checksum(std::string& line) {
  const std::size_t star = line.rfind('*');
  if (star == std::string::npos || star + 3 != line.size()) return false;
  if (!chance(options_.bad_checksum_probability)) return false;
  // Move the low digit to another hex digit: always wrong, still well formed. (Our checksums are
  // upper case.)
  constexpr std::string_view hex = "0123456789ABCDEF";
  const std::size_t at = hex.find(line[star + 2]);
  const std::size_t index = at == std::string_view::npos ? 0 : at;
  std::uniform_int_distribution<std::size_t> step(1, 15);
  line[star + 2] = hex[(index + step(rng_)) % 16];
  return true;
}

}  // namespace cgw::sim
