// Test tool: encodes every message of the J1939 DBC through our encoders -- typical, limit and
// not-available values, wrapped bearings, the native messages on their J1939 PGNs -- and writes
//   LOG:    the frames (gateway at 128, tool at 249) as `candump -L` lines,
//           "(0000000001.000000) can0 18FEE880#002DFFFFD761FFFF",
//   EXPECT: JSON, one entry per frame in log order: its line, PGN, source, destination,
//           priority, the DBC message and what a DBC decoder must decode ("signals": name ->
//           {"value": physical or null = not available, "name": VAL_ name of enumerations}).
// j1939_canmatrix_check.py (canmatrix + dbc/compass_gateway_j1939.dbc) reads both.
//
//   j1939_emitter --log out.log --expect out.json
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "can/candump_format.hpp"
#include "can/j1939/j1939_catalog.hpp"
#include "can/j1939/j1939_codec.hpp"
#include "can/j1939/native_payloads.hpp"
#include "can/j1939/standard_pgns.hpp"
#include "can/protocol_enum_names.hpp"

namespace {

using namespace cgw::can;
using namespace cgw::can::j1939;
using nlohmann::json;

constexpr std::uint8_t kGw = kDefaultGatewayAddress;
constexpr std::uint8_t kTool = kDefaultToolAddress;

json sig(std::optional<double> v, std::string_view name = {}) {
  json j{{"value", v ? json(*v) : json(nullptr)}};
  if (!name.empty()) j["name"] = std::string(name);
  return j;
}
template <class T>
std::optional<double> opt(const std::optional<T>& v) {
  return v ? std::optional<double>(static_cast<double>(*v)) : std::nullopt;
}
template <class E>
json enum_sig(E v) {
  return sig(static_cast<double>(v), wire_name(v));
}
json flag_sig(bool b) {
  return sig(b ? 1.0 : 0.0, b ? "Yes" : "No");
}
json fom_sig(FigureOfMerit f) {
  if (f == FigureOfMerit::not_available) return sig(std::nullopt);
  return sig(static_cast<double>(f), wire_name(f));
}
json state_sig(std::optional<bool> b) {
  if (!b) return sig(std::nullopt);
  return flag_sig(*b);
}

class Emitter {
 public:
  void add(const std::string& label, J1939MessageKind kind, std::span<const std::uint8_t> payload,
           json signals) {
    const J1939MessageSpec& m = j1939_message_spec(kind);
    const J1939Id id = id_for(m, kGw, kTool);
    const can_frame f = make_frame(id, payload);
    char ts[32];
    std::snprintf(ts, sizeof ts, "(%010u.%06u)", 1u + n_ / 1000u, (n_ % 1000u) * 1000u);
    ++n_;
    const std::string line = std::string(ts) + " can0 " + format_log_frame(f);
    log_ += line + "\n";
    expect_.push_back({{"case", std::string(m.name) + "/" + label},
                       {"line", line},
                       {"message", std::string(m.name)},
                       {"pgn", id.pgn},
                       {"src", id.source},
                       {"dst", id.destination},
                       {"prio", id.priority},
                       {"signals", std::move(signals)}});
  }
  const std::string& log() const { return log_; }
  const json& expect() const { return expect_; }

 private:
  std::string log_;
  json expect_ = json::array();
  unsigned n_ = 0;
};

void vds(Emitter& e, const std::string& label, const VehicleDirectionSpeed& m,
         std::optional<double> bearing_expected) {
  e.add(label, J1939MessageKind::vehicle_direction_speed, encode(m),
        {{"CompassBearing", sig(bearing_expected)},
         {"NavigationBasedVehicleSpeed", sig(std::nullopt)},
         {"Pitch", sig(m.pitch_deg)},
         {"Altitude", sig(std::nullopt)}});
}

void ssi(Emitter& e, const std::string& label, const SlopeSensorInformation& m) {
  e.add(label, J1939MessageKind::slope_sensor_information, encode(m),
        {{"PitchAngle", sig(m.pitch_deg)},
         {"RollAngle", sig(m.roll_deg)},
         {"PitchRate", sig(m.pitch_rate_deg_s)},
         {"PitchAngleFigureOfMerit", fom_sig(m.pitch_fom)},
         {"RollAngleFigureOfMerit", fom_sig(m.roll_fom)},
         {"PitchRateFigureOfMerit", fom_sig(m.pitch_rate_fom)},
         {"PitchAndRollCompensated", state_sig(m.compensated)},
         {"RollAndPitchMeasurementLatency", sig(m.latency_ms)}});
}

void standard_pgns(Emitter& e) {
  vds(e, "typical", {.compass_bearing_deg = 90.0, .pitch_deg = -4.32}, 90.0);
  vds(e, "fraction", {.compass_bearing_deg = 123.456, .pitch_deg = 12.345}, 123.456);
  vds(e, "max", {.compass_bearing_deg = 359.99, .pitch_deg = 301.99}, 359.99);
  vds(e, "min", {.compass_bearing_deg = 0.0, .pitch_deg = -200.0}, 0.0);
  vds(e, "wrapped", {.compass_bearing_deg = 450.0, .pitch_deg = 0.0}, 90.0);
  vds(e, "negative", {.compass_bearing_deg = -90.0}, 270.0);
  vds(e, "na", {}, std::nullopt);

  ssi(e, "typical",
      {.pitch_deg = -4.32,
       .roll_deg = 12.346,
       .pitch_fom = FigureOfMerit::fully_functional,
       .roll_fom = FigureOfMerit::fully_functional,
       .compensated = true,
       .latency_ms = 25.0});
  ssi(e, "max",
      {.pitch_deg = 64.51,
       .roll_deg = 64.51,
       .pitch_rate_deg_s = 64.51,
       .pitch_fom = FigureOfMerit::error,
       .roll_fom = FigureOfMerit::degraded,
       .pitch_rate_fom = FigureOfMerit::fully_functional,
       .compensated = false,
       .latency_ms = 125.0});
  ssi(e, "min",
      {.pitch_deg = -64.0,
       .roll_deg = -64.0,
       .pitch_rate_deg_s = -64.0,
       .pitch_fom = FigureOfMerit::degraded,
       .roll_fom = FigureOfMerit::error,
       .pitch_rate_fom = FigureOfMerit::degraded,
       .compensated = true,
       .latency_ms = 0.0});
  ssi(e, "na", {});
}

void native_messages(Emitter& e) {
  const CompassHeadingMsg h{.heading_deg = 123.456,
                            .pitch_deg = -4.321,
                            .roll_deg = 12.345,
                            .reference = HeadingReference::true_north,
                            .compensated = true,
                            .sensor_state = SensorState::ok,
                            .counter = 17,
                            .level_assumed = false};
  e.add("typical", J1939MessageKind::compass_heading, native_payload(h),
        {{"Heading", sig(h.heading_deg)},
         {"Pitch", sig(h.pitch_deg)},
         {"Roll", sig(h.roll_deg)},
         {"HeadingReference", enum_sig(h.reference)},
         {"Compensated", flag_sig(h.compensated)},
         {"LevelAssumed", flag_sig(h.level_assumed)},
         {"SensorState", enum_sig(h.sensor_state)},
         {"Counter", sig(h.counter)}});
  const CompassHeadingMsg na{.heading_deg = std::nullopt,
                             .pitch_deg = std::nullopt,
                             .roll_deg = std::nullopt,
                             .sensor_state = SensorState::no_data,
                             .counter = 254};
  e.add("na", J1939MessageKind::compass_heading, native_payload(na),
        {{"Heading", sig(std::nullopt)},
         {"Pitch", sig(std::nullopt)},
         {"Roll", sig(std::nullopt)},
         {"HeadingReference", enum_sig(na.reference)},
         {"Compensated", flag_sig(false)},
         {"LevelAssumed", flag_sig(false)},
         {"SensorState", enum_sig(na.sensor_state)},
         {"Counter", sig(254)}});

  const CompassFieldMsg f{18.523, -3.071, 44.914, 17};
  e.add("typical", J1939MessageKind::compass_field, native_payload(f),
        {{"FieldX", sig(f.x_body_uT)},
         {"FieldY", sig(f.y_body_uT)},
         {"FieldZ", sig(f.z_body_uT)},
         {"Counter", sig(f.counter)}});
  const CompassFieldRawMsg r{-327.68, 327.66, std::nullopt, 0};
  e.add("limits", J1939MessageKind::compass_field_raw, native_payload(r),
        {{"RawFieldX", sig(r.x_sensor_uT)},
         {"RawFieldY", sig(r.y_sensor_uT)},
         {"RawFieldZ", sig(std::nullopt)},
         {"Counter", sig(0)}});

  const CalibrationStatusMsg s{CalibrationState::collecting, 37.5, 182.25, 1234, Reason::none};
  e.add("typical", J1939MessageKind::calibration_status, native_payload(s),
        {{"State", enum_sig(s.state)},
         {"Progress", sig(s.progress_pct)},
         {"CoverageDeg", sig(s.coverage_deg)},
         {"Samples", sig(opt(s.samples))},
         {"Reason", enum_sig(s.reason)}});
  const CalibrationResultMsg c{4.9244, 9.9233, 0.0075, 0.0081, Quality::good, true};
  e.add("typical", J1939MessageKind::calibration_result, native_payload(c),
        {{"Alpha", sig(c.alpha_deg)},
         {"Beta", sig(c.beta_deg)},
         {"SigmaAlpha", sig(c.sigma_alpha_deg)},
         {"SigmaBeta", sig(c.sigma_beta_deg)},
         {"Quality", enum_sig(*c.quality)},
         {"Active", flag_sig(c.active)}});
  const GatewayHealthMsg g{.uptime_s = 86400,
                           .sensor_state = SensorState::ok,
                           .bus_state = BusState::passive,
                           .serial_lines_accepted = 10,
                           .serial_lines_rejected = 1,
                           .can_frames_dropped = 0,
                           .commands_rejected = 2,
                           .calibration_file = CalibrationFileState::missing};
  e.add("typical", J1939MessageKind::gateway_health, native_payload(g),
        {{"Uptime", sig(opt(g.uptime_s))},
         {"SensorState", enum_sig(g.sensor_state)},
         {"BusState", enum_sig(g.bus_state)},
         {"CalibrationFile", enum_sig(g.calibration_file)},
         {"SerialLinesAccepted", sig(opt(g.serial_lines_accepted))},
         {"SerialLinesRejected", sig(opt(g.serial_lines_rejected))},
         {"CanFramesDropped", sig(opt(g.can_frames_dropped))},
         {"CommandsRejected", sig(opt(g.commands_rejected))}});

  // Cumulative counters: full width, the top value a count (no not-available value).
  const GatewayCountersMsg counters{72000000, 0xFFFFFFFFu};
  e.add("typical", J1939MessageKind::gateway_counters, native_payload(counters),
        {{"SerialLinesAccepted", sig(counters.serial_lines_accepted)},
         {"SerialLinesRejected", sig(counters.serial_lines_rejected)}});
  const GatewayDropsMsg drops{1, 300, 0xFFFF, 2};
  e.add("typical", J1939MessageKind::gateway_drops, native_payload(drops),
        {{"CanRxDroppedKernel", sig(drops.can_rx_dropped_kernel)},
         {"CommandsDroppedBudget", sig(drops.commands_dropped_budget)},
         {"CanFramesDropped", sig(drops.can_frames_dropped)},
         {"CommandsRejected", sig(drops.commands_rejected)}});

  // CompassIntegrity: one frame per page (multiplexor Page); canmatrix decodes the page's signals.
  const CompassIntegrityMountMsg mount{MountState::shift_suspected, 2.61, -0.68, 0.14, 0.12, 4320};
  e.add("mount", J1939MessageKind::compass_integrity, native_payload(mount),
        {{"Page", enum_sig(IntegrityPage::mount)},
         {"MountState", enum_sig(mount.state)},
         {"MountAlpha", sig(mount.alpha_deg)},
         {"MountBeta", sig(mount.beta_deg)},
         {"MountSigmaAlpha", sig(mount.sigma_alpha_deg)},
         {"MountSigmaBeta", sig(mount.sigma_beta_deg)},
         {"WindowTurning", sig(mount.window_turning_deg)}});
  const CompassIntegrityTiltMsg tilt{std::nullopt, std::nullopt, std::nullopt, std::nullopt, false};
  e.add("tilt", J1939MessageKind::compass_integrity, native_payload(tilt),
        {{"Page", enum_sig(IntegrityPage::tilt)},
         {"TiltAlpha", sig(std::nullopt)},
         {"TiltBeta", sig(std::nullopt)},
         {"TiltSigmaAlpha", sig(std::nullopt)},
         {"TiltSigmaBeta", sig(std::nullopt)},
         {"EstimatesDisagree", flag_sig(tilt.estimates_disagree)}});
  const CompassIntegrityDisturbanceMsg dist{true, 4.9, -2.1, 14.2, 7};
  e.add("disturbance", J1939MessageKind::compass_integrity, native_payload(dist),
        {{"Page", enum_sig(IntegrityPage::disturbance)},
         {"Disturbed", flag_sig(dist.disturbed)},
         {"MagnitudeDeviation", sig(dist.magnitude_deviation_uT)},
         {"InclinationDeviation", sig(dist.inclination_deviation_deg)},
         {"HeadingSigma", sig(dist.heading_sigma_deg)},
         {"Disturbances", sig(opt(dist.disturbances))}});

  const GatewayCommandMsg cmd{Opcode::set_declination, 12, -1250};
  e.add("typical", J1939MessageKind::gateway_command, native_payload(cmd),
        {{"Opcode", enum_sig(*cmd.opcode)},
         {"Sequence", sig(opt(cmd.sequence))},
         {"Argument", sig(opt(cmd.argument))}});
  const GatewayCommandAckMsg ack{Opcode::start_calibration, 9, CommandResult::rejected_in_state};
  e.add("typical", J1939MessageKind::gateway_command_ack, native_payload(ack),
        {{"Opcode", enum_sig(*ack.opcode)},
         {"Sequence", sig(opt(ack.sequence))},
         {"Result", enum_sig(ack.result)}});
  const GatewayCommandAckMsg malformed{std::nullopt, std::nullopt, CommandResult::malformed};
  e.add("malformed", J1939MessageKind::gateway_command_ack, native_payload(malformed),
        {{"Opcode", sig(std::nullopt)},
         {"Sequence", sig(std::nullopt)},
         {"Result", enum_sig(malformed.result)}});
}

bool write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  return static_cast<bool>(out.flush());
}

}  // namespace

int main(int argc, char** argv) {
  std::string log_path, expect_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string opt = argv[i];
    if (opt == "--log") log_path = argv[i + 1];
    if (opt == "--expect") expect_path = argv[i + 1];
  }
  if (log_path.empty() || expect_path.empty()) {
    std::cerr << "usage: j1939_emitter --log OUT.log --expect OUT.json\n";
    return 2;
  }
  Emitter e;
  standard_pgns(e);
  native_messages(e);
  if (!write(log_path, e.log()) || !write(expect_path, e.expect().dump(1) + "\n")) {
    std::cerr << "j1939_emitter: cannot write the output files\n";
    return 2;
  }
  return 0;
}
