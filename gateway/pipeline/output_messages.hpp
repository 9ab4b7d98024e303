// Builds the periodic native messages from the pipeline's latest CarrierOutputs. A message
// carries values only when a sample arrived since that message was last sent ("fresh"): faster
// input is decimated, slower input is not padded with repeats — a message without fresh data
// carries not-available values and the sensor state that explains why. Pure.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "can/id_scheme.hpp"
#include "can/messages.hpp"
#include "gateway/pipeline/carrier_outputs.hpp"
#include "gateway/serial/link_machine.hpp"

namespace cgw::gateway {

// What CompassHeading.SensorState says, from the serial link and the device's own alarms.
can::SensorState sensor_state(serial::LinkState link, bool device_alarm) noexcept;

class OutputMessages {
 public:
  // The newest pipeline output (replaces the previous one).
  void update(const CarrierOutputs& outputs) noexcept { latest_ = outputs; }
  const std::optional<CarrierOutputs>& latest() const noexcept { return latest_; }

  // Each call consumes freshness for that message and advances its rolling counter.
  can::CompassHeadingMsg heading(can::SensorState state) noexcept;
  can::CompassFieldMsg field() noexcept;
  can::CompassFieldRawMsg field_raw() noexcept;

 private:
  // The latest outputs if they are newer than what message `kind` last carried.
  const CarrierOutputs* take_fresh(can::MessageKind kind) noexcept;
  std::uint8_t next(can::MessageKind kind) noexcept;

  std::optional<CarrierOutputs> latest_;
  std::array<std::optional<serial::Clock::time_point>, can::kMessageKindCount> last_used_{};
  std::array<std::uint8_t, can::kMessageKindCount> counters_{};
};

}  // namespace cgw::gateway
