#include "gateway/serial/heading_source.hpp"

#include <algorithm>

namespace cgw::serial {
namespace {

// The heading of this sample would be the gateway's heading output.
bool heading_from_the_device(const CompassSample& s) noexcept {
  return s.heading_sensor_deg && !s.field_sensor_uT && !s.source.empty();
}

bool carries_tilt(const CompassSample& s) noexcept {
  return s.pitch_sensor_deg && s.roll_sensor_deg;
}

std::string name(const SourceId& id) {
  return std::string(id.view());
}

}  // namespace

std::string describe(const HeadingSourceEvent& e) {
  const std::string source = name(e.source);
  const std::string previous = name(e.previous);
  switch (e.kind) {
    case HeadingSourceEvent::Kind::locked:
      return "heading source: using " + source +
             (e.why == HeadingSourceEvent::Why::configured ? " (serial.heading_source)"
                                                           : " (the first one seen)");
    case HeadingSourceEvent::Kind::replaced:
      if (e.why == HeadingSourceEvent::Why::locked_source_silent) {
        return "heading source: using " + source + " now; nothing from " + previous + " for " +
               std::to_string(HeadingSourceLock::kSilenceBeforeFailover.count()) + " s";
      }
      return "heading source: using " + source +
             " now, which also gives pitch and roll, instead of " + previous;
    case HeadingSourceEvent::Kind::ignored:
      break;
  }
  return "heading source: " + source + " ignored, the heading comes from " + previous +
         " only (its lines count as rejected: other_heading_source)";
}

HeadingSourceLock::HeadingSourceLock(HeadingSourceSetting setting) noexcept : setting_(setting) {}

void HeadingSourceLock::lock(const CompassSample& s) noexcept {
  locked_ = s.source;
  locked_has_tilt_ = carries_tilt(s);
  last_locked_ = s.arrival;
  reported_count_ = 0;  // after a change every other source is worth its line again
}

std::optional<HeadingSourceEvent> HeadingSourceLock::report_ignored(
    const SourceId& source) noexcept {
  const auto end = reported_.begin() + static_cast<std::ptrdiff_t>(reported_count_);
  if (std::find(reported_.begin(), end, source) != end) return std::nullopt;
  if (reported_count_ == reported_.size()) return std::nullopt;
  reported_[reported_count_++] = source;
  const SourceId in_use =
      setting_.mode == HeadingSourceMode::fixed ? setting_.fixed : locked_.value_or(SourceId{});
  return HeadingSourceEvent{HeadingSourceEvent::Kind::ignored, HeadingSourceEvent::Why::not_used,
                            source, in_use};
}

HeadingSourceLock::Verdict HeadingSourceLock::admit(const CompassSample& s) noexcept {
  using Kind = HeadingSourceEvent::Kind;
  using Why = HeadingSourceEvent::Why;
  if (setting_.mode == HeadingSourceMode::any || !heading_from_the_device(s)) return {};

  if (setting_.mode == HeadingSourceMode::fixed) {
    if (s.source != setting_.fixed) return {false, report_ignored(s.source)};
    if (!locked_) {
      lock(s);
      return {true, HeadingSourceEvent{Kind::locked, Why::configured, s.source, {}}};
    }
    last_locked_ = s.arrival;
    return {};
  }

  if (!locked_) {
    lock(s);
    return {true, HeadingSourceEvent{Kind::locked, Why::first_seen, s.source, {}}};
  }
  if (s.source == *locked_) {
    last_locked_ = s.arrival;
    locked_has_tilt_ = locked_has_tilt_ || carries_tilt(s);
    return {};
  }
  const SourceId previous = *locked_;
  if (!locked_has_tilt_ && carries_tilt(s)) {
    lock(s);
    return {true, HeadingSourceEvent{Kind::replaced, Why::more_complete, s.source, previous}};
  }
  if (s.arrival - last_locked_ >= kSilenceBeforeFailover) {
    lock(s);
    return {true,
            HeadingSourceEvent{Kind::replaced, Why::locked_source_silent, s.source, previous}};
  }
  return {false, report_ignored(s.source)};
}

}  // namespace cgw::serial
