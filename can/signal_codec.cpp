#include "can/signal_codec.hpp"

#include <cmath>

namespace cgw::can {
namespace {

std::uint64_t mask_of(const SignalSpec& s) noexcept {
  return s.length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << s.length) - 1u;
}

// `physical` in raw steps, and whether it lies so far outside the valid range that rounding it to
// an integer could overflow (then only the out-of-range policy matters).
struct Steps {
  double exact;
  bool below;
  bool above;
};
Steps steps_of(const SignalSpec& s, double physical, RawRange r) noexcept {
  const double x = (physical - s.offset) / s.scale;
  return {x, x<static_cast<double>(r.min) - 1.0, x> static_cast<double>(r.max) + 1.0};
}

std::int64_t wrap_into(std::int64_t raw, RawRange r) noexcept {
  const std::int64_t span = r.max - r.min + 1;
  std::int64_t k = (raw - r.min) % span;
  if (k < 0) k += span;
  return r.min + k;
}

}  // namespace

RawRange valid_raw_range(const SignalSpec& s) noexcept {
  return {std::llround((s.minimum - s.offset) / s.scale),
          std::llround((s.maximum - s.offset) / s.scale)};
}

std::int64_t missing_raw(const SignalSpec& s) noexcept {
  return s.has_not_available ? s.not_available_raw : valid_raw_range(s).min;
}

std::int64_t to_raw(const SignalSpec& s, std::optional<double> physical) noexcept {
  if (!physical || !std::isfinite(*physical)) return missing_raw(s);
  const RawRange r = valid_raw_range(s);
  const Steps st = steps_of(s, *physical, r);

  if (s.out_of_range == OutOfRange::wrap) {
    // Reduce in floating point first so that any finite value wraps without overflow.
    const double span = static_cast<double>(r.max - r.min + 1);
    const double reduced = std::fmod(st.exact - static_cast<double>(r.min), span);
    return wrap_into(std::llround(reduced) + r.min, r);
  }
  std::int64_t raw = 0;
  if (st.below) {
    raw = r.min - 1;
  } else if (st.above) {
    raw = r.max + 1;
  } else {
    raw = std::llround(st.exact);
  }
  if (raw >= r.min && raw <= r.max) return raw;
  if (s.out_of_range == OutOfRange::saturate) return raw < r.min ? r.min : r.max;
  return missing_raw(s);
}

SignalValue interpret(const SignalSpec& s, std::int64_t raw) noexcept {
  if (s.has_not_available && raw == s.not_available_raw) {
    return {SignalStatus::not_available, raw, 0.0};
  }
  const RawRange r = valid_raw_range(s);
  if (raw < r.min || raw > r.max) return {SignalStatus::out_of_range, raw, 0.0};
  return {SignalStatus::valid, raw, s.offset + static_cast<double>(raw) * s.scale};
}

std::uint64_t payload_of(const can_frame& f) noexcept {
  std::uint64_t p = 0;
  const std::size_t n = f.len < CAN_MAX_DLEN ? f.len : CAN_MAX_DLEN;
  for (std::size_t i = 0; i < n; ++i)
    p |= std::uint64_t{f.data[i]} << (8 * i);
  return p;
}

std::int64_t extract_raw(std::uint64_t payload, const SignalSpec& s) noexcept {
  const std::uint64_t bits = (payload >> s.start_bit) & mask_of(s);
  if (s.is_signed && s.length > 0 && (bits >> (s.length - 1)) != 0) {
    return static_cast<std::int64_t>(bits) - static_cast<std::int64_t>(mask_of(s)) - 1;
  }
  return static_cast<std::int64_t>(bits);
}

std::uint64_t insert_raw(std::uint64_t payload, const SignalSpec& s, std::int64_t raw) noexcept {
  const std::uint64_t m = mask_of(s);
  const std::uint64_t bits = static_cast<std::uint64_t>(raw) & m;
  return (payload & ~(m << s.start_bit)) | (bits << s.start_bit);
}

can_frame encode_raw(const MessageSpec& m, const IdScheme& ids,
                     std::span<const std::int64_t> raw) noexcept {
  std::uint64_t payload = ~std::uint64_t{0};  // unused bits are sent as 1s
  const auto raw_at = [&](std::size_t i) {
    return i < raw.size() ? raw[i] : missing_raw(m.signals[i]);
  };
  const std::size_t mux = multiplexor_index(m);
  const std::int64_t page = mux < m.signals.size() ? raw_at(mux) : -1;
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const SignalSpec& s = m.signals[i];
    if (!carried_in(s, page)) continue;
    payload = insert_raw(payload, s, raw_at(i));
  }
  can_frame f{};
  f.can_id = can_id(m.kind, ids);
  f.len = m.dlc;
  for (std::size_t i = 0; i < m.dlc; ++i)
    f.data[i] = static_cast<__u8>(payload >> (8 * i));
  return f;
}

can_frame encode_physical(const MessageSpec& m, const IdScheme& ids,
                          std::span<const std::optional<double>> physical) noexcept {
  std::array<std::int64_t, kMaxSignalsPerMessage> raw{};
  const std::size_t n = m.signals.size() < raw.size() ? m.signals.size() : raw.size();
  for (std::size_t i = 0; i < n; ++i) {
    raw[i] = to_raw(m.signals[i], i < physical.size() ? physical[i] : std::nullopt);
  }
  return encode_raw(m, ids, std::span<const std::int64_t>(raw.data(), n));
}

DecodedSignals decode_signals(const MessageSpec& m, const can_frame& f) noexcept {
  DecodedSignals out;
  const std::uint64_t payload = payload_of(f);
  const std::size_t mux = multiplexor_index(m);
  const std::int64_t page = mux < m.signals.size() ? extract_raw(payload, m.signals[mux]) : -1;
  for (const SignalSpec& s : m.signals) {
    if (out.count == out.values.size()) break;
    out.values[out.count++] = carried_in(s, page) ? interpret(s, extract_raw(payload, s))
                                                  : SignalValue{SignalStatus::absent, 0, 0.0};
  }
  return out;
}

bool has_layout_of(const MessageSpec& m, const can_frame& f) noexcept {
  return (f.can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) == 0 && f.len == m.dlc;
}

}  // namespace cgw::can
