// J1939-73 diagnostic messages DM1 (PGN 65226, active DTCs: priority 6, every 1 s and on change)
// and DM2 (PGN 65227, previously active DTCs: on request), which share one layout:
//
//   byte 0   lamp status, 2 bits each: bits 7-6 malfunction indicator (MIL), 5-4 red stop,
//            3-2 amber warning, 1-0 protect; 0 off, 1 on, 3 not available
//   byte 1   lamp flash, same positions; the gateway never flashes: sent 0xFF (do not flash)
//   per DTC, 4 bytes:
//            SPN bits 0-7, SPN bits 8-15, [SPN bits 16-18 in bits 7-5 | FMI in bits 4-0],
//            [conversion method in bit 7 (0) | occurrence count in bits 6-0]
//
// With no DTC the message carries the "no fault" DTC (SPN 0, FMI 0, OC 0) and is padded with 0xFF
// to 8 bytes; one DTC fits one frame (8 bytes, 2 padding bytes 0xFF); more take 2 + 4 n bytes and
// travel through the transport protocol (BAM to global; the kernel's J1939 stack does it). E.g.
// amber lamp on, SPN 3318 FMI 2 OC 5:  04 FF F6 0C 02 05 FF FF.
// The layout agrees with python-can-j1939 (j1939/diagnostic_messages.py) and Open-SAE-J1939
// (DM1.c); DTCs with SPN 0 or 524287 are no fault (as ETI's j1939-84 reads them). Pure, noexcept.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "can/j1939/j1939_enums.hpp"
#include "can/j1939/j1939_message.hpp"

namespace cgw::can::j1939 {

inline constexpr std::uint8_t kDmPriority = 6;
inline constexpr std::uint32_t kDm1CycleTimeMs = 1000;

inline constexpr std::uint32_t kMaxSpn = 524287;                   // 19 bits
inline constexpr std::uint8_t kMaxFmi = 31;                        // 5 bits
inline constexpr std::uint8_t kOccurrenceCountNotAvailable = 127;  // 7 bits all ones
inline constexpr std::uint8_t kMaxOccurrenceCount = 126;           // counts saturate here

struct Dtc {
  std::uint32_t spn = 0;              // suspect parameter number, 19 bits (masked when encoding)
  std::uint8_t fmi = 0;               // failure mode identifier, 5 bits (masked)
  std::uint8_t occurrence_count = 0;  // 0..126 (more is sent as 126), 127 = not available

  friend bool operator==(const Dtc&, const Dtc&) = default;
};

struct LampStatus {
  Lamp mil = Lamp::off;  // malfunction indicator lamp (emissions)
  Lamp red_stop = Lamp::off;
  Lamp amber_warning = Lamp::off;
  Lamp protect = Lamp::off;

  friend bool operator==(const LampStatus&, const LampStatus&) = default;
};

// As many DTCs as the transport protocol can carry: (1785 - 2) / 4.
inline constexpr std::size_t kMaxDtcs = (kMaxJ1939Data - 2) / 4;
inline constexpr std::size_t kMaxDmBytes = 2 + 4 * kMaxDtcs;

struct DiagnosticMessage {
  LampStatus lamps{};
  std::array<Dtc, kMaxDtcs> dtcs{};
  std::size_t dtc_count = 0;

  std::span<const Dtc> active() const noexcept { return {dtcs.data(), dtc_count}; }
  // False (and nothing added) when full.
  bool add(const Dtc& d) noexcept {
    if (dtc_count == dtcs.size()) return false;
    dtcs[dtc_count++] = d;
    return true;
  }

  friend bool operator==(const DiagnosticMessage& a, const DiagnosticMessage& b) noexcept {
    if (!(a.lamps == b.lamps) || a.dtc_count != b.dtc_count) return false;
    for (std::size_t i = 0; i < a.dtc_count; ++i) {
      if (!(a.dtcs[i] == b.dtcs[i])) return false;
    }
    return true;
  }
};

// The encoded length of `m`: 8 with no or one DTC, else 2 + 4 per DTC.
std::size_t dm_length(const DiagnosticMessage& m) noexcept;

// Writes `m` into `out` and returns its length (dm_length), or 0 (nothing written) when `out`
// is shorter than that.
std::size_t encode_dm(const DiagnosticMessage& m, std::span<std::uint8_t> out) noexcept;

// A DM1/DM2 payload: 8 bytes (one DTC slot and 2 padding bytes, whatever they hold), or 2 + 4 n
// bytes; DTCs with SPN 0 or 524287 are skipped (no fault). nullopt for other lengths and for a
// DTC with conversion method 1 (the obsolete SPN layouts of J1939-73 before 2004: its SPN
// cannot be read reliably). The flash byte is not kept.
std::optional<DiagnosticMessage> decode_dm(std::span<const std::uint8_t> payload) noexcept;

}  // namespace cgw::can::j1939
