// compass-sim's faults, from their own random stream (seeded from --seed) so that turning a
// fault on does not change the physics' noise sequence:
//   garbage     random bytes (any value) at a mean rate, sent as bursts ended by CR LF before a
//               line, so they cost themselves and never the following line
//   checksum    a line's checksum replaced by a wrong one, with a probability
//   drops       a line silently not sent, with a probability
//   dropouts    windows of simulated time in which nothing is sent
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace cgw::sim {

struct Dropout {
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct FaultOptions {
  double garbage_bytes_per_s = 0.0;
  double bad_checksum_probability = 0.0;
  double drop_probability = 0.0;
  std::vector<Dropout> dropouts;
};

class FaultInjector {
 public:
  FaultInjector(FaultOptions options, std::uint64_t seed);

  bool in_dropout(double t_s) const noexcept;
  bool drop_line();
  // Garbage accumulated over `dt_s` of simulated time: a CR LF-terminated burst, or empty.
  std::string garbage(double dt_s);
  // Replaces a valid "*hh" by a wrong one (returns whether it did). Lines without one stay.
  bool corrupt_checksum(std::string& line);

 private:
  bool chance(double p);

  FaultOptions options_;
  std::mt19937_64 rng_;
  double garbage_debt_ = 0.0;
};

}  // namespace cgw::sim
