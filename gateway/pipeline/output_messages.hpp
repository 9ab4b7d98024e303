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

// The sensor state at an instant, for every status field (GatewayHealth, the profiles): as
// sensor_state(), except that an open port says NoData until its first sample arrives (the link
// reports `connected` when the port opens, before the device has said anything).
class SensorStateTracker {
 public:
  void on_link(serial::LinkState link) noexcept;
  // Every sample the pipeline processes, with its CarrierOutputs::device_alarm.
  void on_sample(bool device_alarm) noexcept;
  can::SensorState state() const noexcept;

 private:
  serial::LinkState link_ = serial::LinkState::disconnected;
  bool sample_seen_ = false;  // since the port opened
  bool device_alarm_ = false;
};

class OutputMessages {
 public:
  // `configured`: the reference CompassHeading names before the first sample says what the
  // source gives (output.heading_reference).
  explicit OutputMessages(
      can::HeadingReference configured = can::HeadingReference::magnetic) noexcept
      : configured_reference_(configured) {}

  // The newest pipeline output (replaces the previous one).
  void update(const CarrierOutputs& outputs) noexcept { latest_ = outputs; }
  const std::optional<CarrierOutputs>& latest() const noexcept { return latest_; }

  // Each call consumes freshness for that message and advances its rolling counter. A live
  // `state` (Ok, DeviceAlarm) becomes NoData while no sample has arrived since the sensor was
  // last seen not live (and before the first one): not-available values are never Ok.
  can::CompassHeadingMsg heading(can::SensorState state) noexcept;
  can::CompassFieldMsg field() noexcept;
  can::CompassFieldRawMsg field_raw() noexcept;

 private:
  // The latest outputs if they are newer than what message `kind` last carried.
  const CarrierOutputs* take_fresh(can::MessageKind kind) noexcept;
  std::uint8_t next(can::MessageKind kind) noexcept;

  can::SensorState truthful(can::SensorState state) noexcept;

  can::HeadingReference configured_reference_;
  std::optional<CarrierOutputs> latest_;
  // The sensor was not live and nothing newer than `stale_until_` has arrived since.
  bool awaiting_sample_ = true;
  std::optional<SampleKey> stale_until_;
  std::array<std::optional<SampleKey>, can::kMessageKindCount> last_used_{};
  std::array<std::uint8_t, can::kMessageKindCount> counters_{};
};

}  // namespace cgw::gateway
