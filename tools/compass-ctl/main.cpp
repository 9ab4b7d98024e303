// compass-ctl: the operator's tool for calibrating and watching a compass-gateway over CAN
// (SocketCAN). Usage: compass-ctl --help, docs/compass-ctl.md.
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "can/id_scheme.hpp"
#include "can/j1939/j1939_id.hpp"
#include "can/nmea2000/n2k_catalog.hpp"
#include "tools/compass-ctl/ctl_commands.hpp"
#include "tools/compass-ctl/ctl_profile.hpp"

namespace {

using namespace cgw;

void on_sigint(int) {
  ctl::g_interrupted = 1;
}

void install_sigint() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking wait ends at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Calibrate and watch a compass-gateway over CAN (SocketCAN).\n"
      "Exit status: 0 ok; 1 gateway not seen or no answer; 2 usage error; 3 status: the gateway "
      "reports a fault, calibrate: the calibration failed or was rejected, adopt: the gateway "
      "could "
      "not store it; 4 a command was "
      "refused; 130 interrupted (Ctrl-C; calibrate then aborts the session).",
      "compass-ctl"};
  app.set_version_flag("--version", std::string("compass-ctl ") + CGW_VERSION);
  app.require_subcommand(1);
  app.fallthrough();

  std::string iface = "can0";
  int node_id = 0;
  bool extended = false;
  int tool_address = can::kDefaultToolAddress;
  std::string profile = "native";
  ctl::CommonSettings common;
  bool json = false;
  bool no_color = false;
  std::int32_t key = 0;
  app.add_option("--can", iface, "CAN interface the gateway is on")->capture_default_str();
  auto* node_opt = app.add_option(
      "--node-id", node_id,
      "native: the gateway's node id (0..15 with 11-bit IDs, 0..253 with --extended-ids; default "
      "0). nmea2000/j1939: the gateway's source address (0..253); without it the gateway is "
      "found by its NAME from the address claims (docs/compass-ctl.md \"Profiles\")");
  app.add_flag("--extended-ids", extended,
               "native: the gateway uses 29-bit identifiers (its [can] extended_ids)");
  app.add_option("--tool-address", tool_address,
                 "our source address for commands: native with --extended-ids, and nmea2000/j1939 "
                 "(claimed first with a NAME of our own; moved if a lower NAME holds it)")
      ->check(CLI::Range(0, 253))
      ->capture_default_str();
  app.add_option("--profile", profile,
                 "the gateway's network profile (its [can] profile): native, nmea2000 (commands "
                 "on proprietary PGN 61184) or j1939 (Proprietary A/B PGNs, DM1)")
      ->check(CLI::IsMember({"native", "nmea2000", "j1939"}))
      ->capture_default_str();
  int manufacturer_code = can::n2k::kDefaultManufacturerCode;
  app.add_option("--manufacturer-code", manufacturer_code,
                 "nmea2000/j1939: the gateway's NAME manufacturer code (its nmea2000/j1939."
                 "manufacturer_code; also the NMEA 2000 proprietary header)")
      ->check(CLI::Range(0, 2046))
      ->capture_default_str();
  app.add_option("--timeout", common.timeout_s,
                 "seconds to wait for the gateway (its GatewayHealth comes once a second); on "
                 "nmea2000/j1939 without --node-id the wait for its address claim counts in it")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--json", json, "machine-readable output: one JSON object per line and event");
  app.add_flag("--no-color", no_color, "no colours on a terminal (also when NO_COLOR is set)");
  auto* key_opt =
      app.add_option("--key", key,
                     "access key for CommitCalibration, RevertCalibration and "
                     "AdoptMonitorEstimate (the gateway's calibration.access_key), when one is "
                     "configured");

  auto* status = app.add_subcommand(
      "status",
      "Show the gateway: found or not, sensor, bus, counters, calibration, and the integrity "
      "report (mount monitor, tilt estimate, magnetic disturbance). Exit 0 healthy (integrity "
      "warnings are notes), 1 not seen, 3 fault reported.");
  auto* abort = app.add_subcommand(
      "abort", "AbortCalibration: end a running or finished session; what is applied stays.");
  auto* revert = app.add_subcommand(
      "revert", "RevertCalibration: go back to the previous committed calibration (--key).");
  auto* adopt = app.add_subcommand(
      "adopt",
      "AdoptMonitorEstimate: commit the mount monitor's estimate from driving as the new "
      "calibration (--key; revertible with revert). Exit 0 adopted, 4 refused (the monitor has "
      "no verdict yet), 3 not stored.");
  auto* declination = app.add_subcommand(
      "declination", "SetDeclination: the magnetic declination for true heading (not persisted).");
  double declination_deg = 0.0;
  declination
      ->add_option("DEG", declination_deg, "declination in degrees, east positive, -180..180")
      ->required()
      ->check(CLI::Range(-180.0, 180.0));

  auto* calibrate = app.add_subcommand(
      "calibrate",
      "Run a rotation calibration: StartCalibration, live progress while the carrier turns a "
      "full circle, the result in words, then commit (--commit, or asked on a terminal). Ctrl-C "
      "aborts the session (exit 130).");
  ctl::CalibrateSettings cal;
  bool commit = false, no_commit = false;
  auto* commit_flag = calibrate->add_flag("--commit", commit, "commit a good or poor result");
  calibrate->add_flag("--no-commit", no_commit, "never commit (do not ask)")->excludes(commit_flag);
  calibrate
      ->add_option("--timeout", cal.session_timeout_s,
                   "the session's timeout in s, sent with StartCalibration")
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
  calibrate->add_option(
      "--report", cal.report_path,
      "write a calibration report from the CompassFieldRaw frames of the session: FILE.svg, or "
      "FILE.html (one self-contained file)");

  auto* watch = app.add_subcommand(
      "watch",
      "Live table of heading, pitch, roll, field, the integrity report, message rates and drop "
      "counters (in place on a terminal, one block per second otherwise). Ends on Ctrl-C.");
  double duration_s = 0.0;
  watch->add_option("--duration", duration_s, "stop after S seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : ctl::kExitUsage;
  }
  const bool network = profile != "native";
  const int max_node = network    ? can::j1939::kMaxNodeAddress
                       : extended ? can::kMaxExtendedNodeId
                                  : can::kMaxStandardNodeId;
  if (node_id < 0 || node_id > max_node) {
    std::cerr << "compass-ctl: --node-id " << node_id << " is out of range (0.." << max_node
              << ")\n";
    return ctl::kExitUsage;
  }
  if (network && extended) {
    std::cerr << "compass-ctl: --extended-ids is for the native profile (" << profile
              << " always uses 29-bit identifiers)\n";
    return ctl::kExitUsage;
  }
  const auto gw = static_cast<std::uint8_t>(node_id);
  const auto mfr = static_cast<std::uint16_t>(manufacturer_code);
  const std::unique_ptr<ctl::CtlProfile> ctl_profile =
      profile == "nmea2000" ? ctl::make_nmea2000_profile(gw, mfr)
      : profile == "j1939"  ? ctl::make_j1939_profile(gw, mfr)
                            : ctl::make_native_profile(can::default_scheme(extended, gw));
  if (*key_opt) common.key = key;
  if (*calibrate) {
    if (commit) cal.commit = true;
    if (no_commit) cal.commit = false;
  }

  ctl::Output out;
  out.out = &std::cout;
  out.json = json;
  out.terminal = ::isatty(STDOUT_FILENO) == 1;
  out.interactive = out.terminal && ::isatty(STDIN_FILENO) == 1;
  out.color = out.terminal && !no_color && std::getenv("NO_COLOR") == nullptr;
  out.where = "node " + std::to_string(node_id) + " on " + iface;

  install_sigint();
  try {
    ctl::RetryPolicy policy;
    ctl::GatewayLink link(iface, *ctl_profile, static_cast<std::uint8_t>(tool_address), policy);
    if (network) {
      if (const int rc = ctl::find_gateway(
              link, out, common, *node_opt ? std::optional(gw) : std::nullopt, !*status && !*watch);
          rc != ctl::kExitOk) {
        return rc;
      }
      out.where = "address " + std::to_string(link.profile().gateway()) + " on " + iface + " (" +
                  profile + ")";
    }
    if (*status) return ctl::run_status(link, out, common);
    if (*abort) return ctl::run_simple_command(link, out, can::Opcode::abort_calibration, 0);
    if (*revert) {
      return ctl::run_simple_command(link, out, can::Opcode::revert_calibration,
                                     common.key.value_or(0));
    }
    if (*adopt) return ctl::run_adopt(link, out, common);
    if (*declination) {
      return ctl::run_simple_command(link, out, can::Opcode::set_declination,
                                     static_cast<std::int32_t>(std::lround(declination_deg * 100)));
    }
    if (*calibrate) return ctl::run_calibrate(link, out, common, cal);
    if (*watch) return ctl::run_watch(link, out, duration_s);
  } catch (const std::system_error& e) {
    std::cerr << "compass-ctl: " << e.what() << "\n";
    return ctl::kExitNotSeen;
  }
  return ctl::kExitUsage;
}
