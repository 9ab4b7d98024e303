// Which heading sentences to use when one serial line carries several heading sources. An
// NMEA 0183 multiplexer fed by an NMEA 2000 backbone interleaves every instrument's heading
// (signalk-server's samples/n2kd-183-merrimac.log: $24HDG 182.1 and $04HDM 186.5, line after
// line), and a single compass may send one heading in several sentences (HDG magnetic, HDT
// true): used together the published heading, or its reference, would jump with every line.
//
// The lock admits the attitude samples (a heading and no field) of one source, the sentence
// address (SourceId: talker + formatter, "24HDG", or "PTNTHPR"), and drops the others:
//   first_seen (serial.heading_source = "auto", the default): the first source seen. It gives
//     way once to a source that also carries pitch and roll (an HMR3000's PTNTHPR after its
//     HCHDG), and to any other source after the locked one has been silent for
//     kSilenceBeforeFailover (the instrument failed or was unplugged).
//   fixed ("HCHDG"): that source only, whatever else appears.
//   any ("any"): no lock, every heading is used (the behaviour before the lock existed).
// Samples without a source (HMR3300, OS5000), without a heading (XDR, tilt only) or with a field
// (whose heading the gateway computes itself) always pass. Pure: times come from the samples.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "gateway/serial/compass_sample.hpp"

namespace cgw::serial {

enum class HeadingSourceMode : std::uint8_t { first_seen, fixed, any };

struct HeadingSourceSetting {
  HeadingSourceMode mode = HeadingSourceMode::first_seen;
  SourceId fixed;  // the source of mode fixed
  friend bool operator==(const HeadingSourceSetting&, const HeadingSourceSetting&) = default;
};

// "auto", "any", or a sentence address of 2 to SourceId::kMaxLength upper-case letters and
// digits ("HCHDG", "04HDM", "PTNTHPR"); nullopt for anything else. Inline: the configuration
// (cgw_gateway_core) reads the setting without linking the serial input.
inline std::optional<HeadingSourceSetting> heading_source_from_name(std::string_view n) noexcept {
  if (n == "auto") return HeadingSourceSetting{HeadingSourceMode::first_seen, {}};
  if (n == "any") return HeadingSourceSetting{HeadingSourceMode::any, {}};
  if (n.size() < 2 || n.size() > SourceId::kMaxLength) return std::nullopt;
  for (char c : n) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) return std::nullopt;
  }
  return HeadingSourceSetting{HeadingSourceMode::fixed, SourceId::of(n)};
}

inline std::string heading_source_name(const HeadingSourceSetting& s) {
  switch (s.mode) {
    case HeadingSourceMode::first_seen:
      return "auto";
    case HeadingSourceMode::any:
      return "any";
    case HeadingSourceMode::fixed:
      break;
  }
  return std::string(s.fixed.view());
}

// Something about the sources worth one log line: reported once per change, never per line.
struct HeadingSourceEvent {
  enum class Kind : std::uint8_t {
    locked,    // the lock is set: the first source seen, or the configured one appeared
    replaced,  // the lock moved to `source` from `previous` (see `why`)
    ignored,   // `source` is seen for the first time and not used; `previous` is the lock
  };
  enum class Why : std::uint8_t {
    first_seen,            // locked: the first source on the line
    configured,            // locked: the configured source appeared
    more_complete,         // replaced: the new source also carries pitch and roll
    locked_source_silent,  // replaced: nothing from the locked source for kSilenceBeforeFailover
    not_used,              // ignored
  };
  Kind kind = Kind::locked;
  Why why = Why::first_seen;
  SourceId source;
  SourceId previous;
  friend bool operator==(const HeadingSourceEvent&, const HeadingSourceEvent&) = default;
};

// E.g. "heading source: 04HDM ignored, the heading comes from 24HDG only".
std::string describe(const HeadingSourceEvent& e);

class HeadingSourceLock {
 public:
  // Longer than any instrument's output period (1 Hz at the slowest), so that a slow source is
  // not mistaken for a lost one.
  static constexpr std::chrono::seconds kSilenceBeforeFailover{5};
  // Distinct ignored sources reported (one log line each) between lock changes; more are still
  // dropped and counted, silently.
  static constexpr std::size_t kMaxReportedSources = 8;

  explicit HeadingSourceLock(HeadingSourceSetting setting = {}) noexcept;

  struct Verdict {
    bool use = true;
    std::optional<HeadingSourceEvent> event;
  };
  Verdict admit(const CompassSample& s) noexcept;

  // The source in use, once there is one.
  const std::optional<SourceId>& locked() const noexcept { return locked_; }
  const HeadingSourceSetting& setting() const noexcept { return setting_; }

 private:
  void lock(const CompassSample& s) noexcept;
  std::optional<HeadingSourceEvent> report_ignored(const SourceId& source) noexcept;

  HeadingSourceSetting setting_;
  std::optional<SourceId> locked_;
  bool locked_has_tilt_ = false;
  Clock::time_point last_locked_{};
  std::array<SourceId, kMaxReportedSources> reported_{};
  std::size_t reported_count_ = 0;
};

}  // namespace cgw::serial
