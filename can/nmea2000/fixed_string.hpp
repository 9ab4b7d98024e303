// A string of at most N single-byte characters held in place (no allocation), for the fixed
// text fields of NMEA 2000 PGNs (STRING_FIX: e.g. the 32-byte texts of 126996 Product
// Information). Construction from a longer text truncates it to N characters.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace cgw::can::n2k {

template <std::size_t N>
class FixedString {
 public:
  constexpr FixedString() noexcept = default;
  constexpr FixedString(std::string_view s) noexcept  // NOLINT: implicit on purpose
      : size_(std::min(s.size(), N)) {
    std::copy_n(s.begin(), size_, chars_.begin());
  }
  constexpr FixedString(const char* s) noexcept : FixedString(std::string_view(s)) {}  // NOLINT

  constexpr std::string_view view() const noexcept { return {chars_.data(), size_}; }
  constexpr std::size_t size() const noexcept { return size_; }
  static constexpr std::size_t capacity() noexcept { return N; }

  friend constexpr bool operator==(const FixedString& a, const FixedString& b) noexcept {
    return a.view() == b.view();
  }

 private:
  std::array<char, N> chars_{};
  std::size_t size_ = 0;
};

}  // namespace cgw::can::n2k
