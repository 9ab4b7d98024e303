#include "gateway/pipeline/output_messages.hpp"

namespace cgw::gateway {

namespace {
std::size_t index(can::MessageKind k) noexcept {
  return static_cast<std::size_t>(k);
}
}  // namespace

can::SensorState sensor_state(serial::LinkState link, bool device_alarm) noexcept {
  switch (link) {
    case serial::LinkState::disconnected:
      return can::SensorState::disconnected;
    case serial::LinkState::no_data:
      return can::SensorState::no_data;
    case serial::LinkState::connected:
      break;
  }
  return device_alarm ? can::SensorState::device_alarm : can::SensorState::ok;
}

void SensorStateTracker::on_link(serial::LinkState link) noexcept {
  if (link == serial::LinkState::disconnected) sample_seen_ = false;
  link_ = link;
}

void SensorStateTracker::on_sample(bool device_alarm) noexcept {
  sample_seen_ = true;
  device_alarm_ = device_alarm;
}

can::SensorState SensorStateTracker::state() const noexcept {
  if (link_ == serial::LinkState::connected && !sample_seen_) return can::SensorState::no_data;
  return sensor_state(link_, device_alarm_);
}

can::SensorState OutputMessages::truthful(can::SensorState state) noexcept {
  const bool live = state == can::SensorState::ok || state == can::SensorState::device_alarm ||
                    state == can::SensorState::field_disturbed;
  if (!live) {
    awaiting_sample_ = true;
    stale_until_ = latest_ ? std::optional(latest_->key()) : std::nullopt;
    return state;
  }
  if (awaiting_sample_ && latest_ && (!stale_until_ || latest_->key() > *stale_until_)) {
    awaiting_sample_ = false;
  }
  return awaiting_sample_ ? can::SensorState::no_data : state;
}

const CarrierOutputs* OutputMessages::take_fresh(can::MessageKind kind) noexcept {
  if (!latest_) return nullptr;
  auto& used = last_used_[index(kind)];
  if (used && *used >= latest_->key()) return nullptr;
  used = latest_->key();
  return &*latest_;
}

std::uint8_t OutputMessages::next(can::MessageKind kind) noexcept {
  std::uint8_t& c = counters_[index(kind)];
  const std::uint8_t now = c;
  c = can::next_counter(c);
  return now;
}

can::CompassHeadingMsg OutputMessages::heading(can::SensorState state) noexcept {
  can::CompassHeadingMsg m;
  state = truthful(state);
  m.sensor_state = state;
  m.counter = next(can::MessageKind::compass_heading);
  m.reference = latest_ ? latest_->reference : configured_reference_;
  m.compensated = latest_ && latest_->compensated;
  // A stale or disconnected sensor must not look like a live one, whatever was cached.
  if (state != can::SensorState::ok && state != can::SensorState::device_alarm &&
      state != can::SensorState::field_disturbed) {
    take_fresh(can::MessageKind::compass_heading);
    return m;
  }
  if (const CarrierOutputs* o = take_fresh(can::MessageKind::compass_heading)) {
    m.heading_deg = o->heading_deg;
    m.pitch_deg = o->pitch_deg;
    m.roll_deg = o->roll_deg;
    m.level_assumed = o->level_assumed;
    // Degraded, not missing: there is no other heading to give (docs/calibration.md).
    if (m.sensor_state == can::SensorState::ok && o->field_disturbed) {
      m.sensor_state = can::SensorState::field_disturbed;
    }
  }
  return m;
}

can::CompassFieldMsg OutputMessages::field() noexcept {
  can::CompassFieldMsg m;
  m.counter = next(can::MessageKind::compass_field);
  if (const CarrierOutputs* o = take_fresh(can::MessageKind::compass_field)) {
    if (o->field_body_uT) {
      m.x_body_uT = o->field_body_uT->x();
      m.y_body_uT = o->field_body_uT->y();
      m.z_body_uT = o->field_body_uT->z();
    }
  }
  return m;
}

can::CompassFieldRawMsg OutputMessages::field_raw() noexcept {
  can::CompassFieldRawMsg m;
  m.counter = next(can::MessageKind::compass_field_raw);
  if (const CarrierOutputs* o = take_fresh(can::MessageKind::compass_field_raw)) {
    if (o->field_sensor_uT) {
      m.x_sensor_uT = o->field_sensor_uT->x();
      m.y_sensor_uT = o->field_sensor_uT->y();
      m.z_sensor_uT = o->field_sensor_uT->z();
    }
  }
  return m;
}

}  // namespace cgw::gateway
