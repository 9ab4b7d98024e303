// Keeps an HMR3300 in the output mode the calibration session asked for (SwitchSensorMode:
// *M for a session, *H back afterwards) across closed ports and reconnects. Pure: the wiring
// feeds it the session's wishes, link changes, the output kind of each sample and the result
// of each write, and performs the writes it returns (*S, mode, *S: docs/serial-input.md).
//
// A mode command is an NVM write on the device, and *S toggles streaming, so the keeper writes
// only when it knows the device streams (a sample arrived on this connection) and the mode is
// wrong: after a (re)connect it looks at the first sample and writes the wanted mode only if
// the device is not in it. The switch back to *H stays owed until it is written (or the device
// is seen in *H); after that the keeper wants nothing and the device is left alone.
#pragma once

#include <cstdint>
#include <optional>

#include "gateway/calibration/calibration_session_actions.hpp"
#include "gateway/calibration/calibration_session_events.hpp"
#include "gateway/serial/link_machine.hpp"

namespace cgw::gateway {

class SensorModeKeeper {
 public:
  // Write the mode switch now; report the outcome with on_written(ticket, ...).
  struct Write {
    SensorMode mode = SensorMode::field;
    std::uint64_t ticket = 0;
    friend bool operator==(const Write&, const Write&) = default;
  };

  // The session's SwitchSensorMode.
  std::optional<Write> want(SensorMode mode) noexcept;
  void on_link(serial::LinkState state) noexcept;
  // Every sample from the device, before any selection (SensorOutput::unknown is ignored).
  std::optional<Write> on_sample(SensorOutput output) noexcept;
  // Whether the whole switch of `ticket` was written. A failure is retried once the device is
  // seen streaming again (normally after the reconnect that follows a failed write).
  std::optional<Write> on_written(std::uint64_t ticket, bool ok) noexcept;

  // The mode still to be written or kept; empty when the device is left as it is.
  std::optional<SensorMode> wanted() const noexcept { return wanted_; }

 private:
  std::optional<Write> try_write() noexcept;

  std::optional<SensorMode> wanted_;
  bool in_wanted_mode_ = false;  // written or seen on this connection
  bool streaming_ = false;       // a sample arrived on this connection
  std::optional<Write> in_flight_;
  std::uint64_t last_ticket_ = 0;
};

}  // namespace cgw::gateway
