// Which samples drive the outputs and the session when a device sends both attitude-only and
// field samples (an HMR3000 with HPR and XDR on): while field samples flow, they alone do, so
// the heading does not alternate between the device's own and ours, and the sensor does not
// look attitude-only between two field sentences. "Flow" = the last field sample is younger
// than the window (2 s). Pure: arrival times in, a verdict per sample out.
//
// When the gateway itself switches the device out of field output (HMR3300 *M -> *H after a
// calibration) it knows field samples will stop: field_output_ending() ends the window at
// once, and the field lines the device still sends before the switch takes effect do not open
// it again until an attitude sample shows that the switch took effect.
#pragma once

#include <chrono>
#include <optional>

#include "gateway/calibration/calibration_session_events.hpp"
#include "gateway/serial/compass_sample.hpp"

namespace cgw::gateway {

class FieldPreference {
 public:
  static constexpr serial::Clock::duration kDefaultWindow = std::chrono::seconds(2);

  explicit FieldPreference(serial::Clock::duration window = kDefaultWindow) noexcept
      : window_(window) {}

  // Whether a sample of this output kind, arrived at `arrival`, is used.
  bool accept(SensorOutput output, serial::Clock::time_point arrival) noexcept;
  // The gateway commanded the device out of field output.
  void field_output_ending() noexcept;
  // The link closed: the next connection starts without a preference.
  void reset() noexcept;

 private:
  serial::Clock::duration window_;
  std::optional<serial::Clock::time_point> last_field_;
  bool field_ending_ = false;
};

}  // namespace cgw::gateway
