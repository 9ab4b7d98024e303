#include "gateway/pipeline/sensor_mode_keeper.hpp"

namespace cgw::gateway {

namespace {

std::optional<SensorMode> mode_of(SensorOutput output) noexcept {
  switch (output) {
    case SensorOutput::field:
      return SensorMode::field;
    case SensorOutput::attitude_only:
      return SensorMode::attitude;
    case SensorOutput::unknown:
      break;
  }
  return std::nullopt;
}

}  // namespace

std::optional<SensorModeKeeper::Write> SensorModeKeeper::want(SensorMode mode) noexcept {
  wanted_ = mode;
  in_wanted_mode_ = false;
  return try_write();
}

void SensorModeKeeper::on_link(serial::LinkState state) noexcept {
  if (state != serial::LinkState::disconnected) return;
  // Whatever the device is now (power-cycled, replaced, reset), it is judged again from the
  // first sample of the next connection.
  streaming_ = false;
  in_wanted_mode_ = false;
}

std::optional<SensorModeKeeper::Write> SensorModeKeeper::on_sample(SensorOutput output) noexcept {
  const std::optional<SensorMode> seen = mode_of(output);
  if (!seen) return std::nullopt;
  if (!streaming_) {
    streaming_ = true;
    // Only the first sample of a connection is evidence: later ones may still be lines the
    // device sent before a switch took effect.
    if (wanted_ && !in_flight_ && *seen == *wanted_) {
      in_wanted_mode_ = true;
      if (*wanted_ == SensorMode::attitude) wanted_.reset();  // back in *H: nothing owed
    }
  }
  return try_write();
}

std::optional<SensorModeKeeper::Write> SensorModeKeeper::on_written(std::uint64_t ticket,
                                                                    bool ok) noexcept {
  if (!in_flight_ || in_flight_->ticket != ticket) return std::nullopt;
  const SensorMode written = in_flight_->mode;
  in_flight_.reset();
  if (!ok) {
    // Not retried at once: a failed write means the port is going away, and a retry from
    // inside the failure would chase the closing port. The next sample says it streams again.
    streaming_ = false;
    return std::nullopt;
  }
  if (wanted_ && *wanted_ == written) {
    in_wanted_mode_ = true;
    if (written == SensorMode::attitude) wanted_.reset();
    return std::nullopt;
  }
  return try_write();  // the wish changed while the write was in flight
}

std::optional<SensorModeKeeper::Write> SensorModeKeeper::try_write() noexcept {
  if (!wanted_ || in_wanted_mode_ || !streaming_ || in_flight_) return std::nullopt;
  in_flight_ = Write{*wanted_, ++last_ticket_};
  return in_flight_;
}

}  // namespace cgw::gateway
