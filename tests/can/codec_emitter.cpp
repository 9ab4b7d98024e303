// Test tool: puts every native message on a CAN interface through our encoder and transport —
// each at its minimum, maximum, a typical value and not-available — and writes what it gave the
// encoder (physical values, VAL_ names) as JSON, so a third-party decoder can be checked against
// it (tests/can/canmatrix_vcan_test.sh).
//
//   can_codec_emitter --interface vcan0 --expect out.json [--extended] [--node-id N]
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "can/candump_format.hpp"
#include "can/message_catalog.hpp"
#include "can/messages.hpp"
#include "can/signal_codec.hpp"
#include "can/socket_can_transport.hpp"

namespace {

using namespace cgw::can;
using nlohmann::json;

// One signal as the encoder was given it: a physical value (null = not available) and, for
// enumerations, the VAL_ name it must decode to.
json given(const SignalSpec& s, std::optional<double> physical) {
  json j;
  j["value"] = physical ? json(*physical) : json(nullptr);
  if (physical && s.value_name != nullptr) {
    const std::string_view name = s.value_name(static_cast<std::int64_t>(*physical));
    if (!name.empty()) j["name"] = std::string(name);  // raw limits of Opcode have no name
  }
  return j;
}

struct Case {
  std::string label;
  MessageKind kind;
  can_frame frame;
  std::vector<std::optional<double>> physical;  // catalog order
  std::vector<bool> carried;                    // catalog order; empty = every signal
};

// min / max / not-available of every signal at once, through the generic catalog codec. A
// cumulative counter has no not-available value: its "na" case is what the codec sends for a
// missing value, the minimum (and canmatrix must decode that count). A multiplexed message gets
// one case per page (`page` >= 0), its multiplexor set to the page: `physical` then holds the
// carried signals only (nullopt elsewhere), and `carried` says which.
Case generic_case(MessageKind kind, const std::string& label, const IdScheme& ids,
                  std::int64_t page = -1) {
  const MessageSpec& m = message_spec(kind);
  Case c{label, kind, {}, {}, {}};
  const std::size_t mux = multiplexor_index(m);
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const SignalSpec& s = m.signals[i];
    c.carried.push_back(carried_in(s, page));
    if (i == mux) {
      c.physical.push_back(s.offset + static_cast<double>(page) * s.scale);
    } else if (!c.carried.back()) {
      c.physical.push_back(std::nullopt);
    } else if (label == "min") {
      c.physical.push_back(s.minimum);
    } else if (label == "max") {
      c.physical.push_back(s.maximum);
    } else {
      c.physical.push_back(s.has_not_available ? std::nullopt : std::optional<double>(s.minimum));
    }
  }
  c.frame = encode_physical(m, ids, c.physical);
  return c;
}

// The pages of a multiplexed message (the named values of its multiplexor), {-1} otherwise.
std::vector<std::int64_t> pages_of(const MessageSpec& m) {
  const std::size_t mux = multiplexor_index(m);
  if (mux == m.signals.size()) return {-1};
  std::vector<std::int64_t> pages;
  const RawRange r = valid_raw_range(m.signals[mux]);
  for (std::int64_t raw = r.min; raw <= r.max; ++raw) {
    if (!m.signals[mux].value_name(raw).empty()) pages.push_back(raw);
  }
  return pages;
}

// Which signals of `kind` a frame of `page` carries, catalog order.
std::vector<bool> carried_on(MessageKind kind, IntegrityPage page) {
  std::vector<bool> out;
  for (const SignalSpec& s : message_spec(kind).signals)
    out.push_back(carried_in(s, static_cast<std::int64_t>(page)));
  return out;
}

template <class E>
double raw_of(E e) {
  return static_cast<double>(static_cast<int>(e));
}

// Typical values through the typed encoders the gateway uses.
std::vector<Case> typical_cases(const IdScheme& ids) {
  std::vector<Case> out;
  const auto add = [&](MessageKind kind, can_frame f, std::vector<std::optional<double>> p,
                       std::vector<bool> carried = {}) {
    out.push_back(Case{"typical", kind, f, std::move(p), std::move(carried)});
  };
  add(MessageKind::compass_heading,
      encode(CompassHeadingMsg{123.456, -4.321, 12.345, HeadingReference::true_north, true,
                               SensorState::ok, 17, false},
             ids),
      {123.456, -4.321, 12.345, raw_of(HeadingReference::true_north), 1.0, 0.0,
       raw_of(SensorState::ok), 17.0});
  add(MessageKind::compass_field, encode(CompassFieldMsg{18.523, -3.071, 44.914, 17}, ids),
      {18.523, -3.071, 44.914, 17.0});
  add(MessageKind::compass_field_raw, encode(CompassFieldRawMsg{18.77, -2.95, 44.63, 17}, ids),
      {18.77, -2.95, 44.63, 17.0});
  add(MessageKind::gateway_command,
      encode(GatewayCommandMsg{Opcode::set_declination, 12, -1250}, ids),
      {raw_of(Opcode::set_declination), 12.0, -1250.0});
  add(MessageKind::gateway_command_ack,
      encode(GatewayCommandAckMsg{Opcode::start_calibration, 9, CommandResult::rejected_in_state},
             ids),
      {raw_of(Opcode::start_calibration), 9.0, raw_of(CommandResult::rejected_in_state)});
  add(MessageKind::calibration_status,
      encode(CalibrationStatusMsg{CalibrationState::collecting, 37.5, 182.25, 1234, Reason::none},
             ids),
      {raw_of(CalibrationState::collecting), 37.5, 182.25, 1234.0, raw_of(Reason::none)});
  add(MessageKind::calibration_result,
      encode(CalibrationResultMsg{4.9244, 9.9233, 0.0075, 0.0081, Quality::good, true}, ids),
      {4.9244, 9.9233, 0.0075, 0.0081, raw_of(Quality::good), 1.0});
  add(MessageKind::gateway_health,
      encode(GatewayHealthMsg{86400, SensorState::ok, BusState::active, 10, 1, 0, 2,
                              CalibrationFileState::missing},
             ids),
      {86400.0, raw_of(SensorState::ok), raw_of(BusState::active),
       raw_of(CalibrationFileState::missing), 10.0, 1.0, 0.0, 2.0});
  add(MessageKind::gateway_counters, encode(GatewayCountersMsg{72000000, 17}, ids),
      {72000000.0, 17.0});
  add(MessageKind::gateway_drops, encode(GatewayDropsMsg{1, 300, 0, 2}, ids),
      {1.0, 300.0, 0.0, 2.0});
  // CompassIntegrity, one typical frame per page; catalog order: Page, the Mount page's 6, the
  // Tilt page's 5, the Disturbance page's 5 (nullopt: not on this page).
  const std::optional<double> no;
  add(MessageKind::compass_integrity,
      encode(CompassIntegrityMountMsg{MountState::shift_suspected, 2.61, -0.68, 0.14, 0.12, 4320.0},
             ids),
      {raw_of(IntegrityPage::mount), raw_of(MountState::shift_suspected), 2.61, -0.68, 0.14, 0.12,
       4320.0, no, no, no, no, no, no, no, no, no, no},
      carried_on(MessageKind::compass_integrity, IntegrityPage::mount));
  add(MessageKind::compass_integrity,
      encode(CompassIntegrityTiltMsg{1.05, -0.47, 0.31, 0.22, true}, ids),
      {raw_of(IntegrityPage::tilt), no, no, no, no, no, no, 1.05, -0.47, 0.31, 0.22, 1.0, no, no,
       no, no, no},
      carried_on(MessageKind::compass_integrity, IntegrityPage::tilt));
  add(MessageKind::compass_integrity,
      encode(CompassIntegrityDisturbanceMsg{true, 4.9, -2.1, 14.2, 3}, ids),
      {raw_of(IntegrityPage::disturbance), no, no, no, no, no, no, no, no, no, no, no, 1.0, 4.9,
       -2.1, 14.2, 3.0},
      carried_on(MessageKind::compass_integrity, IntegrityPage::disturbance));
  return out;
}

int usage() {
  std::cerr << "usage: can_codec_emitter --interface IF --expect FILE [--extended] [--node-id N]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string iface, expect_path;
  IdScheme ids = default_scheme(false);
  bool extended = false;
  int node = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--interface" && i + 1 < argc) {
      iface = argv[++i];
    } else if (a == "--expect" && i + 1 < argc) {
      expect_path = argv[++i];
    } else if (a == "--extended") {
      extended = true;
    } else if (a == "--node-id" && i + 1 < argc) {
      node = std::atoi(argv[++i]);
    } else {
      return usage();
    }
  }
  if (iface.empty() || expect_path.empty()) return usage();
  ids = default_scheme(extended, static_cast<std::uint8_t>(node));
  if (const auto err = validate(ids)) {
    std::cerr << *err << "\n";
    return 2;
  }

  std::vector<Case> cases;
  for (const MessageSpec& m : kMessageCatalog) {
    for (const std::int64_t page : pages_of(m)) {
      for (const char* label : {"min", "max", "na"})
        cases.push_back(generic_case(m.kind, label, ids, page));
    }
  }
  for (Case& c : typical_cases(ids))
    cases.push_back(std::move(c));

  boost::asio::io_context io;
  SocketCanTransport transport(io.get_executor(), TransportConfig{.interface = iface}, {});
  transport.start();
  json expect = json::array();
  for (const Case& c : cases) {
    const MessageSpec& m = message_spec(c.kind);
    json j;
    j["message"] = std::string(m.name);
    j["case"] = c.label;
    j["frame"] = format_log_frame(c.frame);
    json signals = json::object();
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      if (!c.carried.empty() && !c.carried[i]) continue;  // another page's signal
      signals[std::string(m.signals[i].name)] = given(m.signals[i], c.physical[i]);
    }
    j["signals"] = signals;
    expect.push_back(j);
    if (transport.send(c.frame, TxClass::must_deliver) == PushResult::refused) {
      std::cerr << "send queue refused a frame\n";
      return 1;
    }
    io.run_for(std::chrono::milliseconds(2));
  }
  io.run_for(std::chrono::milliseconds(200));
  const TransportCounters counters = transport.counters();
  if (counters.sent != cases.size() || transport.queued() != 0) {
    std::cerr << "sent " << counters.sent << " of " << cases.size() << " frames\n";
    return 1;
  }
  std::ofstream(expect_path) << expect.dump(1) << "\n";
  std::cout << "emitted " << cases.size() << " frames on " << iface << "\n";
  return 0;
}
