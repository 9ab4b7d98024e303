// Splits a serial byte stream into lines. CR, LF or any mix of them ends a line (devices send
// CR LF, some only one of them); empty lines are skipped. Memory is fixed: a line longer than
// the cap is reported once as over-long and discarded up to the next terminator, after which
// framing resumes (resync), so garbage without line ends can never grow anything. Pure: no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include "gateway/serial/physical_limits.hpp"

namespace cgw::serial {

inline constexpr std::size_t kDefaultMaxLineLength = 256;

class LineFramer {
 public:
  // Throws std::invalid_argument when the cap is 0 or above kMaxLineLength (a configuration
  // error at start-up).
  explicit LineFramer(std::size_t max_line_length = kDefaultMaxLineLength);

  // Calls on_line(std::string_view) for each complete line (without its terminator; the view is
  // valid during the call only) and on_overflow() once for each over-long line.
  template <class OnLine, class OnOverflow>
  void feed(std::span<const char> bytes, OnLine&& on_line, OnOverflow&& on_overflow) {
    for (char c : bytes) {
      if (c == '\r' || c == '\n') {
        if (!discarding_ && length_ > 0) on_line(std::string_view(buffer_.data(), length_));
        length_ = 0;
        discarding_ = false;
      } else if (discarding_) {
        // Skip up to the next terminator.
      } else if (length_ == max_line_length_) {
        discarding_ = true;
        length_ = 0;
        on_overflow();
      } else {
        buffer_[length_++] = c;
      }
    }
  }

  // Drops a partial line (after a reconnect its first bytes belong to another stream).
  void reset() noexcept {
    length_ = 0;
    discarding_ = false;
  }

  std::size_t pending() const noexcept { return length_; }
  bool discarding() const noexcept { return discarding_; }
  std::size_t max_line_length() const noexcept { return max_line_length_; }
  static constexpr std::size_t capacity() noexcept { return kMaxLineLength; }

 private:
  std::array<char, kMaxLineLength> buffer_{};
  std::size_t length_ = 0;
  std::size_t max_line_length_;
  bool discarding_ = false;
};

}  // namespace cgw::serial
