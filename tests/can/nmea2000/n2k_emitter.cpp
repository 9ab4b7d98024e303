// Test tool: encodes every NMEA 2000 PGN of the gateway through our typed encoders -- typical,
// limit and not-available values, wrapped angles, Product Information and PGN lists as fast
// packets with a non-zero sequence counter, the address claim -- and writes
//   LOG:    the frames as `candump -L` lines, "(0000000001.000000) can0 09F11223#00B27A...",
//   EXPECT: JSON, one entry per PGN (single frame or packet) in log order: its identifier, its
//           lines, what canboatjs must decode ("canboat": canboat field id -> expected value) and,
//           for the messages of the NMEA 2000 DBC, what a DBC decoder must decode ("signals").
// The comparers n2k_canboatjs_compare.py (canboatjs, tools/n2k/decode-candump.js) and
// n2k_canmatrix_check.py (canmatrix + dbc/compass_gateway_nmea2000.dbc) read both.
//
//   n2k_emitter --log out.log --expect out.json
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "can/candump_format.hpp"
#include "can/messages.hpp"
#include "can/nmea2000/n2k_catalog.hpp"
#include "can/nmea2000/pgn_list.hpp"
#include "can/nmea2000/product_information.hpp"
#include "can/nmea2000/proprietary.hpp"
#include "can/nmea2000/standard_pgns.hpp"
#include "can/protocol_enum_names.hpp"

namespace {

using namespace cgw::can;
using namespace cgw::can::n2k;
using nlohmann::json;

constexpr std::uint8_t kGw = kDefaultGatewayAddress;
constexpr std::uint8_t kTool = kDefaultToolAddress;
constexpr double kPi = std::numbers::pi;

// Expected canboat value of a number: value and tolerance (half a resolution step); `angle`
// compares modulo 2 pi (wrapped angles).
json num(std::optional<double> v, double resolution, bool angle = false) {
  if (!v) return nullptr;
  json j{{"value", *v}, {"tol", resolution / 2 + 1e-9}};
  if (angle) j["angle"] = true;
  return j;
}
json text(std::string_view s) {
  return json{{"text", std::string(s)}};
}
// Expected DBC value: physical (null = not available) and, for enumerations, the VAL_ name.
json sig(std::optional<double> v, std::string_view name = {}) {
  json j{{"value", v ? json(*v) : json(nullptr)}};
  if (!name.empty()) j["name"] = std::string(name);
  return j;
}

class Emitter {
 public:
  void add(const std::string& label, std::span<const can_frame> frames, json canboat,
           json signals = nullptr, std::string_view dbc_message = {}) {
    const auto id = parse_can_id(frames.front().can_id);
    json e{{"case", label},          {"pgn", id->pgn},       {"src", id->source},
           {"dst", id->destination}, {"prio", id->priority}, {"canboat", std::move(canboat)}};
    json lines = json::array();
    for (const can_frame& f : frames) {
      char ts[32];
      std::snprintf(ts, sizeof ts, "(%010u.%06u)", 1u + n_ / 1000u, (n_ % 1000u) * 1000u);
      ++n_;
      const std::string line = std::string(ts) + " can0 " + format_log_frame(f);
      log_ += line + "\n";
      lines.push_back(line);
    }
    e["lines"] = lines;
    if (!signals.is_null()) {
      e["signals"] = std::move(signals);
      e["message"] = std::string(dbc_message);
    }
    expect_.push_back(std::move(e));
  }
  void add(const std::string& label, const can_frame& f, json canboat, json signals = nullptr,
           std::string_view dbc_message = {}) {
    add(label, std::span<const can_frame>(&f, 1), std::move(canboat), std::move(signals),
        dbc_message);
  }
  const std::string& log() const { return log_; }
  const json& expect() const { return expect_; }

 private:
  std::string log_;
  json expect_ = json::array();
  unsigned n_ = 0;
};

std::optional<double> opt_u8(std::optional<std::uint8_t> v) {
  return v ? std::optional<double>(*v) : std::nullopt;
}

std::optional<double> opt_d(std::optional<std::uint8_t> v) {
  return v ? std::optional<double>(*v) : std::nullopt;
}
std::optional<double> opt_d(std::optional<std::int32_t> v) {
  return v ? std::optional<double>(*v) : std::nullopt;
}
std::optional<double> opt_d(std::optional<std::uint32_t> v) {
  return v ? std::optional<double>(*v) : std::nullopt;
}

std::optional<double> opt_d(std::optional<std::uint16_t> v) {
  return v ? std::optional<double>(*v) : std::nullopt;
}

std::string_view ref_name(DirectionReference r) {
  return lookup_name(r);
}

void vessel_heading(Emitter& e, const std::string& label, const VesselHeading& m,
                    std::optional<double> heading_expected) {
  json cb{{"sid", num(opt_u8(m.sid), 1)},
          {"heading", num(heading_expected, 1e-4, true)},
          {"deviation", num(m.deviation_rad, 1e-4, true)},
          {"variation", num(m.variation_rad, 1e-4, true)}};
  if (!ref_name(m.reference).empty()) cb["reference"] = text(ref_name(m.reference));
  json s{{"SID", sig(opt_u8(m.sid))},
         {"Heading", sig(heading_expected)},
         {"Deviation", sig(m.deviation_rad)},
         {"Variation", sig(m.variation_rad)}};
  s["Reference"] = m.reference == DirectionReference::not_available
                       ? sig(std::nullopt)
                       : sig(static_cast<double>(m.reference), ref_name(m.reference));
  e.add("VesselHeading/" + label, encode(m, N2kRoute{.source = kGw}), cb, s, "VesselHeading");
}

void standard_pgns(Emitter& e) {
  vessel_heading(e, "typical",
                 {.sid = 7,
                  .heading_rad = 1.2345,
                  .deviation_rad = -0.0123,
                  .variation_rad = 0.2468,
                  .reference = DirectionReference::magnetic},
                 1.2345);
  vessel_heading(e, "max",
                 {.sid = 252,
                  .heading_rad = 6.2831,
                  .deviation_rad = 3.1415,
                  .variation_rad = -3.1415,
                  .reference = DirectionReference::true_north},
                 6.2831);
  vessel_heading(e, "min",
                 {.sid = 0,
                  .heading_rad = 0.0,
                  .deviation_rad = -3.1415,
                  .variation_rad = 3.1415,
                  .reference = DirectionReference::error},
                 0.0);
  vessel_heading(
      e, "wrapped",
      {.sid = 8, .heading_rad = 2 * kPi + 0.5, .reference = DirectionReference::magnetic}, 0.5);
  vessel_heading(e, "negative", {.sid = 9, .heading_rad = -0.25}, 2 * kPi - 0.25);
  vessel_heading(e, "na", {.reference = DirectionReference::not_available}, std::nullopt);

  const auto rot = [&](const std::string& label, const RateOfTurn& m) {
    e.add("RateOfTurn/" + label, encode(m, N2kRoute{.source = kGw}),
          {{"sid", num(opt_u8(m.sid), 1)}, {"rate", num(m.rate_rad_s, 3.125e-08)}},
          {{"SID", sig(opt_u8(m.sid))}, {"Rate", sig(m.rate_rad_s)}}, "RateOfTurn");
  };
  rot("typical", {.sid = 7, .rate_rad_s = 0.0123});
  rot("negative", {.sid = 7, .rate_rad_s = -0.5});
  rot("max", {.sid = 252, .rate_rad_s = 67.108863875});
  rot("min", {.sid = 0, .rate_rad_s = -67.10886396875});
  rot("na", {});

  const auto att = [&](const std::string& label, const Attitude& m) {
    e.add("Attitude/" + label, encode(m, N2kRoute{.source = kGw}),
          {{"sid", num(opt_u8(m.sid), 1)},
           {"yaw", num(m.yaw_rad, 1e-4, true)},
           {"pitch", num(m.pitch_rad, 1e-4)},
           {"roll", num(m.roll_rad, 1e-4, true)}},
          {{"SID", sig(opt_u8(m.sid))},
           {"Yaw", sig(m.yaw_rad)},
           {"Pitch", sig(m.pitch_rad)},
           {"Roll", sig(m.roll_rad)}},
          "Attitude");
  };
  att("typical", {.sid = 7, .yaw_rad = -1.2345, .pitch_rad = 0.0523, .roll_rad = -0.1047});
  att("max", {.sid = 252, .yaw_rad = 3.1415, .pitch_rad = 3.1415, .roll_rad = 3.1415});
  att("min", {.sid = 0, .yaw_rad = -3.1415, .pitch_rad = -3.1415, .roll_rad = -3.1415});
  att("na", {});

  const auto var = [&](const std::string& label, const MagneticVariation& m,
                       std::optional<std::string> date) {
    json cb{{"sid", num(opt_u8(m.sid), 1)},
            {"source", text(lookup_name(m.source))},
            {"ageOfService", date ? text(*date) : json(nullptr)},
            {"variation", num(m.variation_rad, 1e-4, true)}};
    e.add("MagneticVariation/" + label, encode(m, N2kRoute{.source = kGw}), cb,
          {{"SID", sig(opt_u8(m.sid))},
           {"Source", sig(static_cast<double>(m.source), lookup_name(m.source))},
           {"AgeOfService", sig(opt_d(m.age_of_service_days))},
           {"Variation", sig(m.variation_rad)}},
          "MagneticVariation");
  };
  var("typical",
      {.sid = 3,
       .source = MagneticVariationSource::manual,
       .age_of_service_days = 20454,
       .variation_rad = -0.0524},
      "2026.01.01");
  var("wmm", {.sid = 0, .source = MagneticVariationSource::wmm_2025, .variation_rad = 3.1415},
      std::nullopt);
  var("na", {.source = MagneticVariationSource::manual}, std::nullopt);

  e.add("Heartbeat/typical",
        encode(Heartbeat{.interval_ms = 60000, .sequence_counter = 17}, N2kRoute{.source = kGw}),
        {{"dataTransmitOffset", text("00:01:00")},
         {"sequenceCounter", num(17, 1)},
         {"controller1State", text("Error Active")},
         {"equipmentStatus", text("Operational")}});
  e.add("Heartbeat/fault",
        encode(Heartbeat{.interval_ms = 2500,
                         .sequence_counter = 252,
                         .controller1_state = ControllerState::bus_off,
                         .controller2_state = ControllerState::error_passive,
                         .equipment_status = EquipmentStatus::fault},
               N2kRoute{.source = kGw}),
        {{"dataTransmitOffset", text("00:00:02.50000")},
         {"sequenceCounter", num(252, 1)},
         {"controller1State", text("Bus Off")},
         {"controller2State", text("Error Passive")},
         {"equipmentStatus", text("Fault")}});

  e.add("IsoAcknowledgement/nak",
        encode(IsoAcknowledgement{.control = IsoControl::nak, .pgn = 130306},
               N2kRoute{.source = kGw, .destination = kTool}),
        {{"control", text("NAK")}, {"groupFunction", nullptr}, {"pgn", num(130306, 1)}});
  e.add("IsoAcknowledgement/access-denied",
        encode(IsoAcknowledgement{.control = IsoControl::access_denied,
                                  .group_function = 2,
                                  .pgn = kPgnProductInformation},
               N2kRoute{.source = kGw}),
        {{"control", text("Access Denied")},
         {"groupFunction", num(2, 1)},
         {"pgn", num(kPgnProductInformation, 1)}});
  e.add("IsoRequest/product-information",
        encode(IsoRequest{kPgnProductInformation}, N2kRoute{.source = kTool, .destination = kGw}),
        {{"pgn", num(kPgnProductInformation, 1)}});
  e.add("IsoRequest/address-claim-global",
        encode(IsoRequest{kPgnIsoAddressClaim}, N2kRoute{.source = kTool}),
        {{"pgn", num(kPgnIsoAddressClaim, 1)}});
  // The research doc's example NAME: unique 12345, manufacturer 2046, function 140, class 60
  // Navigation, Marine, arbitrary address capable.
  e.add("IsoAddressClaim/typical",
        encode(IsoAddressClaim{0xC0788C00FFC03039ull}, N2kRoute{.source = kGw}),
        {{"uniqueNumber", num(12345, 1)},
         {"manufacturerCode", num(2046, 1)},
         {"deviceInstanceLower", num(0, 1)},
         {"deviceInstanceUpper", num(0, 1)},
         {"deviceFunction", num(140, 1)},
         {"spare", num(0, 1)},
         {"deviceClass", text("Navigation")},
         {"systemInstance", num(0, 1)},
         {"industryGroup", text("Marine Industry")},
         {"arbitraryAddressCapable", text("Yes")}});
}

void fast_packets(Emitter& e) {
  FastPacketEncoder enc;
  enc.set_next_sequence(kPgnProductInformation, 5);
  const auto product = [&](const std::string& label, const ProductInformation& p) {
    const FastPacketFrames frames = encode(p, N2kRoute{.source = kGw}, enc);
    json cb{{"nmea2000Version", num(p.nmea2000_version / 1000.0, 0.001)},
            {"productCode", num(p.product_code, 1)},
            {"modelId", text(p.model_id.view())},
            {"softwareVersionCode", text(p.software_version.view())},
            {"modelVersion", text(p.model_version.view())},
            {"modelSerialCode", text(p.model_serial_code.view())},
            {"certificationLevel", text(p.certification_level == 0 ? "Level A" : "Level B")},
            {"loadEquivalency", num(p.load_equivalency, 1)}};
    e.add("ProductInformation/" + label, frames.view(), cb);
  };
  product("typical", {.nmea2000_version = 2100,
                      .product_code = 4660,
                      .model_id = "compass-gateway",
                      .software_version = "0.1.0",
                      .model_version = "HMR3000 + CGW rev A",
                      .model_serial_code = "CGW-000123",
                      .certification_level = 1,
                      .load_equivalency = 1});
  product("full-length texts", {.nmea2000_version = 3000,
                                .product_code = 65532,
                                .model_id = "ABCDEFGHIJKLMNOPQRSTUVWXYZ012345",
                                .software_version = "0123456789abcdefghijklmnopqrstuv",
                                .model_version = "x",
                                .model_serial_code = "Serial: 0001/02-03 (test) #42 ok",
                                .certification_level = 0,
                                .load_equivalency = 4});

  enc.set_next_sequence(kPgnPgnList, 6);
  const auto list = [&](const std::string& label, PgnListFunction fn,
                        std::vector<std::uint32_t> pgns) {
    const PgnList l = make_pgn_list(fn, pgns);
    const FastPacketFrames frames = encode(l, N2kRoute{.source = kGw, .destination = kTool}, enc);
    json entries = json::array();
    for (const std::uint32_t p : pgns)
      entries.push_back(json{{"pgn", num(p, 1)}});
    e.add("PgnList/" + label, frames.view(),
          {{"functionCode", text(lookup_name(fn))}, {"list", entries}});
  };
  list("transmit", PgnListFunction::transmit,
       {59392, 59904, 60928, 126464, 126993, 126996, 127250, 127251, 127257, 127258, 61184, 65281,
        65282, 65285, 65286, 65288});
  list("receive", PgnListFunction::receive, {59392, 59904, 60928, 61184});
  list("one entry", PgnListFunction::transmit, {127250});  // a single-frame fast packet
}

// Proprietary: canboatjs sees only the generic header (manufacturer, industry) and the data
// bytes; the values are the DBC's business (signals).
json proprietary_canboat(const can_frame& f) {
  std::string data;
  for (std::size_t i = 2; i < f.len; ++i) {
    char b[4];
    std::snprintf(b, sizeof b, "%s%02x", data.empty() ? "" : " ", f.data[i]);
    data += b;
  }
  return {{"manufacturerCode", num(kDefaultManufacturerCode, 1)},
          {"industryCode", text("Marine Industry")},
          {"data", text(data)}};
}
json header_signals() {
  return {{"ManufacturerCode", sig(kDefaultManufacturerCode)},
          {"IndustryCode", sig(kIndustryMarine, "Marine")}};
}
template <class E>
json enum_sig(E v) {
  return sig(static_cast<double>(v), wire_name(v));
}
json flag_sig(bool b) {
  return sig(b ? 1.0 : 0.0, b ? "Yes" : "No");
}
void proprietary_pgns(Emitter& e) {
  const N2kRoute to_gateway{.source = kTool, .destination = kGw};
  const N2kRoute to_tool{.source = kGw, .destination = kTool};
  const N2kRoute broadcast{.source = kGw};

  const auto command = [&](const std::string& label, const GatewayCommandMsg& m) {
    const can_frame f = encode(m, to_gateway);
    json s = header_signals();
    s["Opcode"] = m.opcode ? enum_sig(*m.opcode) : sig(std::nullopt);
    s["Sequence"] = sig(opt_d(m.sequence));
    s["Argument"] = sig(opt_d(m.argument));
    e.add("CalibrationCommand/" + label, f, proprietary_canboat(f), s, "CalibrationCommand");
  };
  command("typical", {Opcode::start_calibration, 1, 120});
  command("declination", {Opcode::set_declination, 254, -18000});
  command("max", {Opcode::set_declination, 254, 2147483646});
  command("min", {Opcode::start_calibration, 0, -2147483647 - 1});
  command("na", {});

  const auto ack = [&](const std::string& label, const GatewayCommandAckMsg& m) {
    const can_frame f = encode(m, to_tool);
    json s = header_signals();
    s["Opcode"] = m.opcode ? enum_sig(*m.opcode) : sig(std::nullopt);
    s["Sequence"] = sig(opt_d(m.sequence));
    s["Result"] = enum_sig(m.result);
    e.add("CalibrationCommandAck/" + label, f, proprietary_canboat(f), s, "CalibrationCommandAck");
  };
  ack("typical", {Opcode::start_calibration, 1, CommandResult::ok});
  ack("malformed", {std::nullopt, std::nullopt, CommandResult::malformed});
  ack("max", {Opcode::set_declination, 254, CommandResult::malformed});

  const auto status = [&](const std::string& label, const CalibrationStatusMsg& m) {
    const can_frame f = encode(m, broadcast);
    json s = header_signals();
    s["State"] = enum_sig(m.state);
    s["Progress"] = sig(m.progress_pct);
    s["CoverageDeg"] = sig(m.coverage_deg);
    s["Samples"] = sig(opt_d(m.samples));
    s["Reason"] = enum_sig(m.reason);
    e.add("CalibrationStatus/" + label, f, proprietary_canboat(f), s, "CalibrationStatus");
  };
  status("typical", {CalibrationState::collecting, 42.5, 153.2, 1234, Reason::none});
  status("max", {CalibrationState::committed, 100.0, 360.0, 65534, Reason::non_finite_input});
  status("min", {CalibrationState::idle, 0.0, 0.0, 0, Reason::none});
  status("na", {CalibrationState::failed, std::nullopt, std::nullopt, std::nullopt,
                Reason::insufficient_coverage});

  const auto result = [&](const std::string& label, const CalibrationResultMsg& m) {
    const std::array<can_frame, 2> f = encode(m, broadcast);
    json s = header_signals();
    s["Alpha"] = sig(m.alpha_deg);
    s["Beta"] = sig(m.beta_deg);
    s["Quality"] = enum_sig(*m.quality);
    s["Active"] = flag_sig(m.active);
    e.add("CalibrationResult/" + label, f[0], proprietary_canboat(f[0]), s, "CalibrationResult");
    json t = header_signals();
    t["SigmaAlpha"] = sig(m.sigma_alpha_deg);
    t["SigmaBeta"] = sig(m.sigma_beta_deg);
    t["Quality"] = enum_sig(*m.quality);
    t["Active"] = flag_sig(m.active);
    e.add("CalibrationResultSigma/" + label, f[1], proprietary_canboat(f[1]), t,
          "CalibrationResultSigma");
  };
  result("typical", {1.234, -0.567, 0.012, 0.0345, Quality::good, true});
  result("max", {32.766, 32.766, 4.095, 4.095, Quality::rejected, false});
  result("min", {-32.768, -32.768, 0.0, 0.0, Quality::good, false});
  result("na", {std::nullopt, std::nullopt, std::nullopt, std::nullopt, Quality::poor, false});

  const auto field = [&](const std::string& label, const CompassFieldMsg& m) {
    const can_frame f = encode(m, broadcast);
    json s = header_signals();
    s["FieldX"] = sig(m.x_body_uT);
    s["FieldY"] = sig(m.y_body_uT);
    s["FieldZ"] = sig(m.z_body_uT);
    e.add("CompassField/" + label, f, proprietary_canboat(f), s, "CompassField");
  };
  field("typical", {18.52, -3.07, 44.91, 0});
  field("limits", {327.66, -327.68, 0.0, 0});
  field("na", {});
  const auto raw = [&](const std::string& label, const CompassFieldRawMsg& m) {
    const can_frame f = encode(m, broadcast);
    json s = header_signals();
    s["RawFieldX"] = sig(m.x_sensor_uT);
    s["RawFieldY"] = sig(m.y_sensor_uT);
    s["RawFieldZ"] = sig(m.z_sensor_uT);
    e.add("CompassFieldRaw/" + label, f, proprietary_canboat(f), s, "CompassFieldRaw");
  };
  raw("typical", {-12.34, 5.67, -40.01, 0});
  raw("limits", {-327.68, 327.66, -0.01, 0});
  raw("na", {});
}

}  // namespace

int main(int argc, char** argv) {
  std::string log_path, expect_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--log") log_path = argv[i + 1];
    if (a == "--expect") expect_path = argv[i + 1];
  }
  if (log_path.empty() || expect_path.empty()) {
    std::cerr << "usage: n2k_emitter --log FILE --expect FILE\n";
    return 2;
  }
  Emitter e;
  standard_pgns(e);
  fast_packets(e);
  proprietary_pgns(e);
  std::ofstream(log_path) << e.log();
  std::ofstream(expect_path) << e.expect().dump(1) << "\n";
  std::cout << "n2k_emitter: " << e.expect().size() << " PGNs written to " << log_path << "\n";
  return 0;
}
