// Internal to the typed codecs of can/nmea2000 (standard_pgns.cpp, proprietary.cpp): collects a
// catalog message's raw values by signal index (bound by name at compile time with
// n2k_signal_index) and builds the frame, and reads a received one the same way. Physical values
// in the catalog's units; signals never set stay not available.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>

#include "can/nmea2000/n2k_catalog.hpp"
#include "can/nmea2000/n2k_codec.hpp"
#include "can/signal_codec.hpp"

namespace cgw::can::n2k::detail {

template <class E>
std::optional<double> as_physical(E e) noexcept {
  return static_cast<double>(static_cast<std::int64_t>(e));
}
template <class T>
std::optional<double> as_physical(const std::optional<T>& v) noexcept {
  if (!v) return std::nullopt;
  return static_cast<double>(*v);
}

// [0, 2 pi) for headings; [-pi, pi] for signed angles (the catalog's wrap handles the edge).
inline std::optional<double> heading_0_2pi(std::optional<double> a) noexcept {
  if (!a || !std::isfinite(*a)) return std::nullopt;
  double r = std::fmod(*a, 2.0 * std::numbers::pi);
  if (r < 0.0) r += 2.0 * std::numbers::pi;
  return r;
}
inline std::optional<double> angle_pm_pi(std::optional<double> a) noexcept {
  if (!a || !std::isfinite(*a)) return std::nullopt;
  return std::remainder(*a, 2.0 * std::numbers::pi);
}

template <N2kMessageKind K>
class FrameBuilder {
 public:
  FrameBuilder() noexcept {
    for (std::size_t i = 0; i < spec().signals.size(); ++i)
      raw_[i] = spec().signals[i].not_available_raw;
  }
  FrameBuilder& set(std::size_t index, std::optional<double> physical) noexcept {
    raw_[index] = to_raw(spec().signals[index], physical);
    return *this;
  }
  can_frame build(const N2kRoute& r,
                  std::uint16_t manufacturer_code = kDefaultManufacturerCode) const noexcept {
    return encode_raw(spec(), id_for(spec(), r),
                      std::span<const std::int64_t>(raw_.data(), spec().signals.size()),
                      manufacturer_code);
  }

 private:
  static constexpr const N2kMessageSpec& spec() noexcept { return n2k_message_spec(K); }
  std::array<std::int64_t, kMaxSignalsPerMessage> raw_{};
};

template <N2kMessageKind K>
class FrameReader {
 public:
  explicit FrameReader(std::span<const std::uint8_t> payload) noexcept
      : decoded_(decode_signals(n2k_message_spec(K), payload)) {}
  std::optional<double> value(std::size_t index) const noexcept {
    return decoded_.values[index].value();
  }
  std::int64_t raw(std::size_t index) const noexcept { return decoded_.values[index].raw; }
  SignalStatus status(std::size_t index) const noexcept { return decoded_.values[index].status; }
  template <class E>
  E enumeration(std::size_t index) const noexcept {
    return static_cast<E>(static_cast<std::uint8_t>(raw(index)));
  }
  template <class E>
  std::optional<E> optional_enumeration(std::size_t index) const noexcept {
    if (status(index) == SignalStatus::not_available) return std::nullopt;
    return enumeration<E>(index);
  }
  template <class T>
  std::optional<T> integer(std::size_t index) const noexcept {
    if (!value(index)) return std::nullopt;
    return static_cast<T>(raw(index));
  }
  bool flag(std::size_t index) const noexcept { return raw(index) == 1; }

 private:
  DecodedSignals decoded_;
};

}  // namespace cgw::can::n2k::detail
