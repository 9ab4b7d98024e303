// What the gateway knows about the CARRIER (vehicle/vessel body frame: x forward, y right,
// z down) after one compass sample went through the compensation: the values that the CAN
// messages CompassHeading, CompassField and CompassFieldRaw carry. Degrees and microtesla.
// Every value is optional: a value the sample could not give is sent as not-available, never
// as a made-up number.
#pragma once

#include <compare>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "can/protocol_enums.hpp"
#include "gateway/serial/compass_sample.hpp"

namespace cgw::gateway {

// Which sample outputs came from, in the order they came: its arrival, then the reader's number
// for the lines of one read (they share one clock reading). "Fresh" means a greater key.
struct SampleKey {
  serial::Clock::time_point time{};
  std::uint64_t number = 0;
  friend auto operator<=>(const SampleKey&, const SampleKey&) = default;
};

struct CarrierOutputs {
  serial::Clock::time_point sample_time{};
  std::uint64_t sample_number = 0;  // CompassSample::number

  SampleKey key() const noexcept { return {sample_time, sample_number}; }

  std::optional<double> heading_deg;  // carrier x axis, [0, 360), w.r.t. `reference`
  can::HeadingReference reference = can::HeadingReference::magnetic;  // of heading_deg
  std::optional<double> pitch_deg;                                    // carrier, nose up positive
  std::optional<double> roll_deg;  // carrier, right side down positive

  std::optional<Eigen::Vector3d> field_body_uT;    // carrier frame, compensated
  std::optional<Eigen::Vector3d> field_sensor_uT;  // sensor frame, as measured (raw)

  // Deviation of heading_deg still known but not applied (magnetic = heading + deviation, east
  // positive): the committed in-plane iron's effect at this heading when iron correction is
  // off. Unset when the iron correction is applied or there is no iron model.
  std::optional<double> deviation_east_deg;

  bool compensated = false;    // the committed installation calibration was applied
  bool level_assumed = false;  // a field heading without tilt data: the carrier assumed level
  bool device_alarm = false;   // the device flagged its own reading unusable

  // The field disturbance detector's verdict on this sample (gateway/pipeline/
  // integrity_monitor.hpp): the heading is the measured one but degraded while disturbed, and
  // its estimated 1-sigma (unset without a calibration that has a swing to compare with).
  bool field_disturbed = false;
  std::optional<double> heading_sigma_deg;
};

}  // namespace cgw::gateway
