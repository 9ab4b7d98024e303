// Numbers as text for the DBC writer and the decoder output: plain decimal notation (no exponent),
// so "0.0005" rather than "5e-04", and the shortest text that reads back as the same double.
#pragma once

#include <string>

namespace cgw::can {

// The shortest fixed-notation text that round-trips `v` ("0.01", "-327.68", "2147483646").
std::string shortest_decimal(double v);

// How many decimals show one step of `scale` exactly (0.01 -> 2, 0.0005 -> 4, 0.5 -> 1, 1 -> 0).
int decimals_for_step(double scale) noexcept;

// `v` with exactly `decimals` decimals.
std::string fixed_decimal(double v, int decimals);

}  // namespace cgw::can
