// compass-ctl's plain-words text for what the gateway reports: reason codes (while collecting
// and at the end), command acks (with the state they were answered in), states, sensor, bus and
// calibration-file states, and the integrity report (the CompassIntegrity pages: mount monitor,
// tilt estimate, field disturbance). Pure: enums and numbers in, English out; the wire names
// themselves come from can/protocol_enum_names.hpp. Angles in degrees, field in µT.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "can/messages.hpp"
#include "can/nmea2000/n2k_enums.hpp"
#include "can/protocol_enums.hpp"

namespace cgw::ctl {

// A reason code said as advice. `coverage_deg` (when known) makes coverage advice concrete
// ("only 212° of the circle covered — keep turning"); `collecting` selects the live wording.
std::string reason_words(can::Reason r, std::optional<double> coverage_deg, bool collecting);

std::string state_words(can::CalibrationState s);
std::string sensor_words(can::SensorState s);
std::string bus_words(can::BusState s);
std::string calibration_file_words(can::CalibrationFileState s);
std::string quality_words(can::Quality q);
// NMEA 2000 Heartbeat controller state ("error passive").
std::string controller_state_words(can::n2k::ControllerState s);
// A J1939 DM1 DTC in words: the gateway's own (docs/j1939.md "DTCs") by name, with SPN and FMI.
std::string dtc_words(std::uint32_t spn, std::uint8_t fmi);
// Whether an active DTC makes `status` report a fault: all of the gateway's but those about the
// calibration itself (none, stale, poor: the gateway works, uncompensated or less accurate) and
// the integrity conditions (mount shift suspected, estimates disagree, field disturbed: notes,
// as on the native bus), and any DTC that is not the gateway's.
bool dtc_is_fault(std::uint32_t spn, std::uint8_t fmi);

// The integrity report in words, one line per CompassIntegrity page (what follows "mount:",
// "tilt:", "magnetic field:"). `applied` is the calibration the gateway applies (a
// CalibrationResult with Active = Yes; ignored otherwise): a suspected shift is set beside it.
// `mount`: the Mount page, which says whether anything is monitored and whether there was a
// magnetic estimate the tilt one was compared with.
std::string mount_words(const can::CompassIntegrityMountMsg& m,
                        const std::optional<can::CalibrationResultMsg>& applied = std::nullopt);
std::string tilt_words(const can::CompassIntegrityTiltMsg& t,
                       const std::optional<can::CompassIntegrityMountMsg>& mount);
std::string field_words(const can::CompassIntegrityDisturbanceMsg& d);

// What an ack means for the operator. `state` is the calibration state last seen from the
// gateway (explains RejectedInState); `attempts` > 1 means earlier frames went unanswered, so a
// RejectedInState may be the gateway having taken the first attempt (see interpret_ack).
std::string ack_words(can::Opcode op, can::CommandResult result,
                      std::optional<can::CalibrationState> state);

// Whether a command reached its goal. The gateway does not de-duplicate sequence numbers, so a
// retry after a lost ack is answered RejectedInState by a gateway that took the first frame:
// when the state seen afterwards is the one the command leads to, that counts as done.
struct AckVerdict {
  bool success = false;
  std::string words;
};
AckVerdict interpret_ack(can::Opcode op, can::CommandResult result, int attempts,
                         std::optional<can::CalibrationState> state_after);

}  // namespace cgw::ctl
