// One reading of the compass as the serial input delivers it to the pipeline: whatever the line
// carried, converted at the input boundary to our units (degrees, microtesla, g) and still in
// the SENSOR frame (docs/conventions.md: x forward, y right, z down, nominally the body frame;
// the misalignment between them is what calib/ estimates and removes).
//
// Every measurement is optional because protocols differ (HMR3300 *H carries attitude only,
// *M field only; OS5000 can carry everything). The arrival time comes from an injected clock.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include <Eigen/Core>

namespace cgw::serial {

using Clock = std::chrono::steady_clock;

// Device-reported status (HMR3000 PTNTHPR letters, saturation, ...), as a bit set.
enum class DeviceStatus : std::uint16_t {
  none = 0,
  heading_alarm = 1u << 0,  // the device flags its heading unusable
  pitch_alarm = 1u << 1,
  roll_alarm = 1u << 2,
  field_saturated = 1u << 3,  // a magnetometer axis saturated (null XDR field)
  field_warning = 1u << 4,    // magnitude outside the device's warn limits
  tilt_warning = 1u << 5,
  calibrating = 1u << 6,  // the device is in its own calibration/tuning mode
  // The line's field is beyond any magnetometer (kFieldMagnitudeLimit_uT): a wrong scale or a
  // corrupt line. The parser dropped the field and kept the rest of the line.
  field_implausible = 1u << 7,
};
constexpr DeviceStatus operator|(DeviceStatus a, DeviceStatus b) noexcept {
  return static_cast<DeviceStatus>(static_cast<std::uint16_t>(a) | static_cast<std::uint16_t>(b));
}
constexpr bool has(DeviceStatus set, DeviceStatus flag) noexcept {
  return (static_cast<std::uint16_t>(set) & static_cast<std::uint16_t>(flag)) != 0;
}

// Which reference the device's own heading uses.
enum class HeadingReference : std::uint8_t { magnetic, true_north };

// The sentence a sample came from: its NMEA address, talker and formatter ("HCHDG", "24HDG") or
// a proprietary one ("PTNTHPR"). Empty for protocols without sentence names (HMR3300, OS5000)
// and for an address longer than kMaxLength. It tells heading sources apart on a line that a
// multiplexer shares between instruments (gateway/serial/heading_source.hpp).
class SourceId {
 public:
  static constexpr std::size_t kMaxLength = 8;

  constexpr SourceId() noexcept = default;
  // Empty when `address` is empty or longer than kMaxLength.
  static constexpr SourceId of(std::string_view address) noexcept {
    SourceId id;
    if (address.size() > kMaxLength) return id;
    for (std::size_t i = 0; i < address.size(); ++i)
      id.text_[i] = address[i];
    id.size_ = static_cast<std::uint8_t>(address.size());
    return id;
  }
  constexpr std::string_view view() const noexcept { return {text_.data(), size_}; }
  constexpr bool empty() const noexcept { return size_ == 0; }
  friend constexpr bool operator==(const SourceId&, const SourceId&) = default;

 private:
  std::array<char, kMaxLength> text_{};
  std::uint8_t size_ = 0;
};

struct CompassSample {
  Clock::time_point arrival{};
  // The reader's count of the samples it delivered (from 1; 0 = not from a reader). The lines of
  // one read share its one clock reading, so `arrival` alone does not tell two samples apart.
  std::uint64_t number = 0;

  // The compass's own attitude of its SENSOR frame (it knows nothing of the mounting error).
  std::optional<double> heading_sensor_deg;  // [0, 360), clockwise from north
  HeadingReference heading_reference = HeadingReference::magnetic;
  std::optional<double> pitch_sensor_deg;  // nose up positive
  std::optional<double> roll_sensor_deg;   // right side down positive

  // Magnetic field in the sensor frame, microtesla (1 gauss = 100 uT).
  std::optional<Eigen::Vector3d> field_sensor_uT;
  // Specific force measured by the device's accelerometer, sensor frame, in g.
  std::optional<Eigen::Vector3d> accel_sensor_g;

  // What the device reported beside the measurements, when it did (NMEA HDG deviation and
  // variation, east positive; OS5000 temperature). Informational: the pipeline does not need them.
  std::optional<double> deviation_east_deg;
  std::optional<double> variation_east_deg;
  std::optional<double> temperature_degC;

  DeviceStatus status = DeviceStatus::none;
  SourceId source;  // the sentence's address, when the protocol has one
};

// True when the sample carries at least one measurement (a status-only sample, e.g. an HMR3000
// HPR sentence with every value in alarm, carries none). Only these keep the link out of no_data.
inline bool has_measurement(const CompassSample& s) noexcept {
  return s.heading_sensor_deg || s.pitch_sensor_deg || s.roll_sensor_deg || s.field_sensor_uT ||
         s.accel_sensor_g;
}

}  // namespace cgw::serial
