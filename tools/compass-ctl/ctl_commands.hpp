// The subcommands of compass-ctl (status, abort, revert, declination, adopt, calibrate, watch):
// each drives a GatewayLink and prints through Output (text, or one JSON object per event), and
// returns the exit status (docs/compass-ctl.md "Exit status").
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/compass-ctl/gateway_link.hpp"

namespace cgw::ctl {

inline constexpr int kExitOk = 0;
inline constexpr int kExitNotSeen = 1;  // no answer / gateway not seen
inline constexpr int kExitUsage = 2;
inline constexpr int kExitFault = 3;    // status: fault reported; calibrate: failed or rejected
inline constexpr int kExitRefused = 4;  // a command was refused
inline constexpr int kExitInterrupted = 130;

struct Output {
  std::ostream* out;
  bool json = false;
  bool color = true;
  bool terminal = false;     // stdout is a terminal: live displays redraw in place
  bool interactive = false;  // stdin and stdout are terminals: may ask questions
  std::string where;         // "node 0 on vcan0"

  void event(const nlohmann::ordered_json& j) const;
  void text(const std::string& s) const;
};

struct CommonSettings {
  double timeout_s = 3.0;  // waiting for the gateway
  std::optional<std::int32_t> key;
};

// Runs a command, waits briefly for the state it leads to, prints its ack in words (or as an
// "ack" event) and returns whether it reached its goal (interpret_ack).
bool report_command(GatewayLink& link, const Output& out, can::Opcode op, std::int32_t argument,
                    CommandOutcome& outcome);

// NMEA 2000 / J1939, before any subcommand: the gateway's address, given (--node-id) or found
// by its NAME among the address claims (exit 1 when none claimed within the timeout, 2 when
// several did: --node-id must say which); then, when `claim` (a subcommand that sends commands),
// the tool's own address claimed (exit 1 when none could be had).
int find_gateway(GatewayLink& link, const Output& out, const CommonSettings& c,
                 std::optional<std::uint8_t> given, bool claim);

int run_status(GatewayLink& link, const Output& out, const CommonSettings& c);
int run_simple_command(GatewayLink& link, const Output& out, can::Opcode op, std::int32_t argument);

// AdoptMonitorEstimate (argument: the access key), then the calibration the gateway applied.
// Exit 0 adopted (the new CalibrationResult shown), 4 refused (no verdict of the monitor yet,
// a session running, wrong key), 3 the gateway could not store it, 1 no answer.
int run_adopt(GatewayLink& link, const Output& out, const CommonSettings& c);

struct CalibrateSettings {
  std::optional<bool> commit;  // nullopt: ask on a terminal, else leave uncommitted
  int session_timeout_s = 300;
  std::string report_path;  // empty: no report
};
int run_calibrate(GatewayLink& link, const Output& out, const CommonSettings& c,
                  const CalibrateSettings& s);

int run_watch(GatewayLink& link, const Output& out, double duration_s);

}  // namespace cgw::ctl
