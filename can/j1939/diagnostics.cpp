#include "can/j1939/diagnostics.hpp"

namespace cgw::can::j1939 {
namespace {

constexpr std::size_t kLampBytes = 2;
constexpr std::size_t kDtcBytes = 4;
constexpr std::size_t kSingleFrame = 8;

std::uint8_t lamp_bits(Lamp l) noexcept {
  return static_cast<std::uint8_t>(static_cast<std::uint8_t>(l) & 0x3u);
}

std::uint8_t lamp_byte(const LampStatus& s) noexcept {
  return static_cast<std::uint8_t>(lamp_bits(s.mil) << 6 | lamp_bits(s.red_stop) << 4 |
                                   lamp_bits(s.amber_warning) << 2 | lamp_bits(s.protect));
}

Lamp lamp_at(std::uint8_t byte, unsigned shift) noexcept {
  return static_cast<Lamp>(
      static_cast<std::uint8_t>((static_cast<unsigned>(byte) >> shift) & 0x3u));
}

void put_dtc(const Dtc& d, std::span<std::uint8_t> out) noexcept {
  const std::uint32_t spn = d.spn & kMaxSpn;
  std::uint8_t oc = d.occurrence_count;
  if (oc > kOccurrenceCountNotAvailable) oc = kMaxOccurrenceCount;
  out[0] = static_cast<std::uint8_t>(spn & 0xFFu);
  out[1] = static_cast<std::uint8_t>((spn >> 8) & 0xFFu);
  out[2] = static_cast<std::uint8_t>(((spn >> 16) & 0x7u) << 5 | (d.fmi & kMaxFmi));
  out[3] = oc;  // conversion method 0 in bit 7
}

}  // namespace

std::size_t dm_length(const DiagnosticMessage& m) noexcept {
  const std::size_t n = m.dtc_count < m.dtcs.size() ? m.dtc_count : m.dtcs.size();
  const std::size_t len = kLampBytes + kDtcBytes * (n == 0 ? 1 : n);
  return len < kSingleFrame ? kSingleFrame : len;
}

std::size_t encode_dm(const DiagnosticMessage& m, std::span<std::uint8_t> out) noexcept {
  const std::size_t len = dm_length(m);
  if (out.size() < len) return 0;
  for (std::size_t i = 0; i < len; ++i)
    out[i] = 0xFF;
  out[0] = lamp_byte(m.lamps);
  out[1] = 0xFF;  // flash: do not flash
  const std::span<const Dtc> dtcs = m.active();
  if (dtcs.empty()) {
    put_dtc(Dtc{}, out.subspan(kLampBytes, kDtcBytes));  // the "no fault" DTC: all zero
  }
  for (std::size_t i = 0; i < dtcs.size(); ++i) {
    put_dtc(dtcs[i], out.subspan(kLampBytes + kDtcBytes * i, kDtcBytes));
  }
  return len;
}

std::optional<DiagnosticMessage> decode_dm(std::span<const std::uint8_t> payload) noexcept {
  const std::size_t len = payload.size();
  std::size_t slots = 0;
  if (len == kSingleFrame) {
    slots = 1;
  } else if (len > kSingleFrame && len <= kMaxDmBytes && (len - kLampBytes) % kDtcBytes == 0) {
    slots = (len - kLampBytes) / kDtcBytes;
  } else {
    return std::nullopt;
  }
  DiagnosticMessage m;
  const std::uint8_t lamps = payload[0];
  m.lamps = {.mil = lamp_at(lamps, 6),
             .red_stop = lamp_at(lamps, 4),
             .amber_warning = lamp_at(lamps, 2),
             .protect = lamp_at(lamps, 0)};
  for (std::size_t i = 0; i < slots; ++i) {
    const std::span<const std::uint8_t> b = payload.subspan(kLampBytes + kDtcBytes * i, kDtcBytes);
    const std::uint32_t spn =
        std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | (std::uint32_t{b[2]} >> 5) << 16;
    if (spn == 0 || spn == kMaxSpn) continue;      // no fault
    if ((b[3] & 0x80u) != 0) return std::nullopt;  // conversion method 1: obsolete layout
    m.add(Dtc{.spn = spn,
              .fmi = static_cast<std::uint8_t>(b[2] & kMaxFmi),
              .occurrence_count = static_cast<std::uint8_t>(b[3] & 0x7Fu)});
  }
  return m;
}

}  // namespace cgw::can::j1939
