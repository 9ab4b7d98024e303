// What the serial reader has seen since it was created, for the gateway's status output and the
// tests. Lines are counted once each: accepted (a sample delivered), a device message (banner,
// command reply), or rejected with one reason (RejectReason::too_long counts the framer's
// over-long lines).
#pragma once

#include <array>
#include <cstdint>
#include <numeric>

#include "gateway/serial/parse_result.hpp"

namespace cgw::serial {

struct ReaderCounters {
  std::uint64_t bytes_received = 0;
  std::uint64_t lines_accepted = 0;
  std::uint64_t device_messages = 0;
  std::array<std::uint64_t, kRejectReasonCount> rejected{};
  std::uint64_t connects = 0;       // successful opens
  std::uint64_t reconnects = 0;     // successful opens after the first
  std::uint64_t disconnects = 0;    // an open port lost (read/write error, EOF)
  std::uint64_t open_failures = 0;  // attempts that failed (device absent, permissions, ...)
  std::uint64_t no_data_events = 0;
  std::uint64_t commands_written = 0;
  std::uint64_t commands_failed = 0;  // not connected, or the write failed

  std::uint64_t rejected_for(RejectReason r) const noexcept {
    return rejected[static_cast<std::size_t>(r)];
  }
  std::uint64_t rejected_total() const noexcept {
    return std::accumulate(rejected.begin(), rejected.end(), std::uint64_t{0});
  }
};

}  // namespace cgw::serial
