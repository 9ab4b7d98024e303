#include "gateway/pipeline/field_preference.hpp"

namespace cgw::gateway {

bool FieldPreference::accept(SensorOutput output, serial::Clock::time_point arrival) noexcept {
  switch (output) {
    case SensorOutput::field:
      if (!field_ending_) last_field_ = arrival;
      return true;
    case SensorOutput::attitude_only:
      field_ending_ = false;  // the switch took effect; a later field sample means field again
      return !(last_field_ && arrival - *last_field_ < window_);
    case SensorOutput::unknown:
      break;
  }
  return true;
}

void FieldPreference::field_output_ending() noexcept {
  last_field_.reset();
  field_ending_ = true;
}

void FieldPreference::reset() noexcept {
  last_field_.reset();
  field_ending_ = false;
}

}  // namespace cgw::gateway
