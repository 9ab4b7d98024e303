// What the fuzz targets of tests/fuzz share: the invariant check that makes a broken promise a
// crash libFuzzer reports (with the input saved), and the binary record format of the CAN frame
// targets, so that one seed corpus layout (tests/fuzz/make_corpus.py) serves all of them.
#pragma once

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <span>
#include <string_view>

#include <linux/can.h>

namespace cgw::fuzz {

// A violated invariant: say which, then abort, so that libFuzzer saves the input as a crash.
[[noreturn]] inline void invariant_failed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "fuzz invariant violated: %s (%s:%d)\n", what, file, line);
  std::abort();
}

#define CGW_FUZZ_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::cgw::fuzz::invariant_failed(#cond, __FILE__, __LINE__))

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) noexcept {
  return {reinterpret_cast<const char*>(data), size};
}

inline bool finite_or_absent(const std::optional<double>& v) noexcept {
  return !v || std::isfinite(*v);
}

// One received frame of a CAN target's input. Each record is 14 bytes:
//   [0]     time since the previous frame, in 4 ms steps (0..1020 ms: beyond the 750 ms
//           timeouts of fast packets and J1939 transport)
//   [1..4]  can_id, little-endian, with the kernel's CAN_EFF/RTR/ERR flags
//   [5]     len: taken modulo 65, since the repo's own candump parser gives CAN FD lengths up
//           to 64 to the same decoders (can/candump_format.hpp); data beyond 8 bytes is absent
//   [6..13] data
// A trailing partial record is ignored.
inline constexpr std::size_t kFrameRecordSize = 14;
inline constexpr std::chrono::milliseconds kFrameTimeStep{4};

struct FrameRecord {
  std::chrono::milliseconds advance{};
  can_frame frame{};
};

inline FrameRecord frame_record(std::span<const std::uint8_t, kFrameRecordSize> r) noexcept {
  FrameRecord out;
  out.advance = r[0] * kFrameTimeStep;
  out.frame.can_id = static_cast<canid_t>(r[1]) | static_cast<canid_t>(r[2]) << 8 |
                     static_cast<canid_t>(r[3]) << 16 | static_cast<canid_t>(r[4]) << 24;
  out.frame.len = static_cast<__u8>(r[5] % 65);
  for (std::size_t i = 0; i < CAN_MAX_DLEN; ++i)
    out.frame.data[i] = r[6 + i];
  return out;
}

// Calls fn(const FrameRecord&) for every whole record of the input.
template <class Fn>
void for_each_frame(const std::uint8_t* data, std::size_t size, Fn&& fn) {
  for (std::size_t at = 0; at + kFrameRecordSize <= size; at += kFrameRecordSize) {
    fn(frame_record(std::span<const std::uint8_t, kFrameRecordSize>(data + at, kFrameRecordSize)));
  }
}

// The data bytes a decoder may read of a frame: at most the 8 that can_frame holds.
inline std::span<const std::uint8_t> frame_bytes(const can_frame& f) noexcept {
  return {f.data, f.len < CAN_MAX_DLEN ? f.len : std::size_t{CAN_MAX_DLEN}};
}

}  // namespace cgw::fuzz
