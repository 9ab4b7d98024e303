#include "can/number_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace cgw::can {

std::string shortest_decimal(double v) {
  if (v == 0.0) return "0";  // also turns -0 into 0
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  return std::string(buf, r.ptr);
}

int decimals_for_step(double scale) noexcept {
  int d = 0;
  double step = std::fabs(scale);
  while (d < 9 && std::fabs(step - std::round(step)) > 1e-9 * std::fabs(scale) + 1e-12) {
    step *= 10.0;
    ++d;
  }
  return d;
}

std::string fixed_decimal(double v, int decimals) {
  char buf[400];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s.find_first_not_of("-0.") == std::string::npos && s.front() == '-') s.erase(0, 1);
  return s;
}

}  // namespace cgw::can
