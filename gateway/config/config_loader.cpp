#include "gateway/config/config_loader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include <linux/can.h>
#include <net/if.h>

#include "gateway/config/config_names.hpp"
#include "gateway/config/strict_parse.hpp"

#ifndef CGW_VERSION
#define CGW_VERSION "unknown"
#endif

namespace cgw::gateway {
namespace {

// A value as a source delivers it, before the key's own checks.
using Value = std::variant<std::int64_t, double, bool, std::string, std::vector<std::string>>;

// text_list: a TOML array of strings; on the command line a repeatable flag.
enum class Kind { integer, number, boolean, text, text_list };

using Setter = std::function<std::optional<std::string>(GatewayConfig&, const Value&)>;
using Shower = std::function<std::string(const GatewayConfig&)>;

struct KeySpec {
  std::string key;
  std::string flag;
  Kind kind;
  std::string type;  // for --help
  std::string description;
  Setter set;
  Shower show;
};

std::string hex_byte(unsigned char b) {
  constexpr std::string_view digits = "0123456789ABCDEF";
  return {digits[b >> 4], digits[b & 0x0F]};
}

std::string format_number(double v) {
  std::array<char, 64> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), ec == std::errc{} ? ptr : buf.data());
  // Keep TOML's float syntax: "10" would read back as an integer, which is fine for us, but a
  // float looks like a float in the docs and the example file.
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string in_quotes(std::string_view s) {
  return "\"" + std::string(s) + "\"";
}

// Range check helpers return the reason text, or nothing when the value is fine.
std::optional<std::string> check_range(double v, double lo, double hi, bool lo_open) {
  if ((lo_open ? v <= lo : v < lo) || v > hi) {
    return "out of range " + std::string(lo_open ? "(" : "[") + format_number(lo) + ", " +
           format_number(hi) + "]";
  }
  return std::nullopt;
}

// ---- key builders -------------------------------------------------------------------------

template <class T, class Access>
KeySpec integer_key(std::string key, std::string flag, std::string desc, Access access,
                    std::int64_t lo, std::int64_t hi) {
  KeySpec s{std::move(key), std::move(flag), Kind::integer, "INT", std::move(desc), {}, {}};
  s.set = [access, lo, hi](GatewayConfig& c, const Value& v) -> std::optional<std::string> {
    const auto i = std::get<std::int64_t>(v);
    if (i < lo || i > hi) {
      return "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    }
    access(c) = static_cast<T>(i);
    return std::nullopt;
  };
  s.show = [access](const GatewayConfig& c) -> std::string {
    return std::to_string(static_cast<std::int64_t>(access(c)));
  };
  return s;
}

template <class Access>
KeySpec number_key(std::string key, std::string flag, std::string desc, Access access, double lo,
                   double hi, bool lo_open) {
  KeySpec s{std::move(key), std::move(flag), Kind::number, "NUMBER", std::move(desc), {}, {}};
  s.set = [access, lo, hi, lo_open](GatewayConfig& c,
                                    const Value& v) -> std::optional<std::string> {
    const double d = std::get<double>(v);
    if (auto why = check_range(d, lo, hi, lo_open)) return why;
    access(c) = d;
    return std::nullopt;
  };
  s.show = [access](const GatewayConfig& c) -> std::string { return format_number(access(c)); };
  return s;
}

template <class Access>
KeySpec bool_key(std::string key, std::string flag, std::string desc, Access access) {
  KeySpec s{std::move(key), std::move(flag), Kind::boolean, "BOOL", std::move(desc), {}, {}};
  s.set = [access](GatewayConfig& c, const Value& v) -> std::optional<std::string> {
    access(c) = std::get<bool>(v);
    return std::nullopt;
  };
  s.show = [access](const GatewayConfig& c) -> std::string {
    return std::string(access(c) ? "true" : "false");
  };
  return s;
}

template <class E, class Access>
KeySpec enum_key(std::string key, std::string flag, std::string desc, Access access) {
  KeySpec s{
      std::move(key), std::move(flag), Kind::text, name_choices<E>(), std::move(desc), {}, {}};
  s.set = [access](GatewayConfig& c, const Value& v) -> std::optional<std::string> {
    const auto e = enum_from_name<E>(std::get<std::string>(v));
    if (!e) return "not one of " + name_choices<E>();
    access(c) = *e;
    return std::nullopt;
  };
  s.show = [access](const GatewayConfig& c) -> std::string {
    return in_quotes(name_of(access(c)));
  };
  return s;
}

// A non-empty text of at most max_length bytes, without control characters.
template <class Access>
KeySpec text_key(std::string key, std::string flag, std::string desc, Access access,
                 std::size_t max_length, bool may_be_empty = false) {
  KeySpec s{std::move(key), std::move(flag), Kind::text, "TEXT", std::move(desc), {}, {}};
  s.set = [access, max_length, may_be_empty](GatewayConfig& c,
                                             const Value& v) -> std::optional<std::string> {
    const auto& t = std::get<std::string>(v);
    if (t.empty() && !may_be_empty) return "must not be empty";
    if (t.size() > max_length) return "longer than " + std::to_string(max_length) + " bytes";
    if (std::any_of(t.begin(), t.end(),
                    [](char ch) { return static_cast<unsigned char>(ch) < 0x20; })) {
      return "contains control characters";
    }
    access(c) = t;
    return std::nullopt;
  };
  s.show = [access](const GatewayConfig& c) -> std::string {
    return in_quotes(std::string(access(c)));
  };
  return s;
}

// A command-line value in quotes with control and non-ASCII bytes escaped, so that an error
// message about a stray CR or tab shows it instead of performing it.
std::string quoted_escaped(std::string_view t) {
  std::string out = "\"";
  for (char ch : t) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '\t') {
      out += "\\t";
    } else if (ch == '\r') {
      out += "\\r";
    } else if (ch == '\n') {
      out += "\\n";
    } else if (u < 0x20 || u > 0x7E) {
      out += "\\x" + hex_byte(u);
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

// TOML array syntax, for --help and messages (the commands are printable ASCII).
std::string toml_string_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (const auto& t : items) {
    if (out.size() > 1) out += ", ";
    out += '"';
    for (char ch : t) {
      if (ch == '"' || ch == '\\') out += '\\';
      out += ch;
    }
    out += '"';
  }
  return out + "]";
}

// The command lines of serial.init_commands: what the device's command parser takes, and no
// line end (the reader appends CR LF, the line end both Honeywell compasses expect).
std::optional<std::string> check_init_commands(const std::vector<std::string>& commands) {
  if (commands.size() > kMaxInitCommands) {
    return "more than " + std::to_string(kMaxInitCommands) + " commands";
  }
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const std::string& c = commands[i];
    const std::string which = "command " + std::to_string(i + 1);
    if (c.empty()) return which + " is empty";
    if (c.size() > kMaxInitCommandBytes) {
      return which + " is longer than " + std::to_string(kMaxInitCommandBytes) + " bytes";
    }
    const auto bad = std::find_if(c.begin(), c.end(), [](char ch) {
      const auto u = static_cast<unsigned char>(ch);
      return u < 0x20 || u > 0x7E;
    });
    if (bad != c.end()) {
      return which + " contains a byte that is not printable ASCII (0x" +
             hex_byte(static_cast<unsigned char>(*bad)) + "); line ends are added by the gateway";
    }
  }
  return std::nullopt;
}

constexpr std::array kBaudRates{2400, 4800, 9600, 19200, 38400, 57600, 115200};

std::string baud_choices() {
  std::string out;
  for (int b : kBaudRates) {
    if (!out.empty()) out += '|';
    out += std::to_string(b);
  }
  return out;
}

std::string hex(std::uint32_t v) {
  std::ostringstream os;
  os << "0x" << std::hex << std::uppercase << v;
  return os.str();
}

constexpr double kMaxRateHz = 100.0;
constexpr double kMinRateHz = 0.01;

// The table of every key. Order = order in --help, the docs and the example file.
std::vector<KeySpec> make_specs() {
  std::vector<KeySpec> k;
  using C = GatewayConfig;

  // [serial]
  k.push_back(text_key(
      "serial.device", "--serial", "Serial device of the compass (prefer /dev/serial/by-id/...)",
      [](auto& c) -> auto& { return c.serial.device; }, 4095));
  {
    KeySpec s = integer_key<int>(
        "serial.baud", "--baud", "Baud rate (8N1)", [](auto& c) -> auto& { return c.serial.baud; },
        0, std::numeric_limits<int>::max());
    s.type = baud_choices();
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto b = std::get<std::int64_t>(v);
      if (std::find(kBaudRates.begin(), kBaudRates.end(), b) == kBaudRates.end()) {
        return "not a supported baud rate (" + baud_choices() + ")";
      }
      c.serial.baud = static_cast<int>(b);
      return std::nullopt;
    };
    k.push_back(std::move(s));
  }
  k.push_back(enum_key<SerialProtocol>(
      "serial.protocol", "--protocol", "Compass protocol",
      [](auto& c) -> auto& { return c.serial.protocol; }));
  k.push_back(enum_key<PitchRollOrder>(
      "serial.pitch_roll_order", "--pitch-roll-order",
      "Order of the tilt fields in an HMR3300 heading-mode line",
      [](auto& c) -> auto& { return c.serial.pitch_roll_order; }));
  {
    KeySpec s{"serial.magnetometer_scale_uT",
              "--magnetometer-scale",
              Kind::number,
              "NUMBER",
              "Microtesla per unit of the device's field values (unset: the protocol's default)",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const double d = std::get<double>(v);
      if (auto why = check_range(d, 0.0, 1e6, true)) return why;
      c.serial.magnetometer_scale_uT = d;
      return std::nullopt;
    };
    s.show = [](const C& c) {
      return c.serial.magnetometer_scale_uT ? format_number(*c.serial.magnetometer_scale_uT)
                                            : std::string{};
    };
    k.push_back(std::move(s));
  }
  {
    KeySpec s{"serial.no_data_timeout_s",
              "--no-data-timeout",
              Kind::number,
              "NUMBER",
              "Seconds without a valid sample before SensorState becomes NoData",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const double d = std::get<double>(v);
      if (auto why = check_range(d, 0.1, 60.0, false)) return why;
      c.serial.no_data_timeout = std::chrono::milliseconds(std::lround(d * 1000.0));
      return std::nullopt;
    };
    s.show = [](const C& c) {
      return format_number(static_cast<double>(c.serial.no_data_timeout.count()) / 1000.0);
    };
    k.push_back(std::move(s));
  }
  k.push_back(bool_key(
      "serial.accept_missing_checksum", "--accept-missing-checksum",
      "Accept NMEA sentences that carry no *hh checksum",
      [](auto& c) -> auto& { return c.serial.accept_missing_checksum; }));
  {
    KeySpec s{"serial.heading_source",
              "--heading-source",
              Kind::text,
              "auto|any|ADDRESS",
              "Heading sentences used on a line with several: auto (the first source seen), "
              "any (all), or one sentence address such as HCHDG",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto h = serial::heading_source_from_name(std::get<std::string>(v));
      if (!h) {
        return "not auto, any or a sentence address (talker and sentence, upper-case letters "
               "and digits, 2 to " +
               std::to_string(serial::SourceId::kMaxLength) + " of them, e.g. HCHDG)";
      }
      c.serial.heading_source = *h;
      return std::nullopt;
    };
    s.show = [](const C& c) {
      return in_quotes(serial::heading_source_name(c.serial.heading_source));
    };
    k.push_back(std::move(s));
  }
  k.push_back(text_key(
      "serial.sensor_id", "--sensor-id",
      "Identity of the compass stored with its calibration (empty: the serial device path)",
      [](auto& c) -> auto& { return c.serial.sensor_id; }, 255, true));
  {
    KeySpec s{"serial.init_commands",
              "--init-command",
              Kind::text_list,
              "TEXT",
              "Command line sent to the compass after every (re)connect, CR LF appended; "
              "repeat the flag for several, in order; --init-command \"\" sends none",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto& commands = std::get<std::vector<std::string>>(v);
      if (auto why = check_init_commands(commands)) return why;
      c.serial.init_commands = commands;
      return std::nullopt;
    };
    s.show = [](const C& c) { return toml_string_list(c.serial.init_commands); };
    k.push_back(std::move(s));
  }

  // [can]
  k.push_back(enum_key<ProfileKind>(
      "can.profile", "--profile",
      "How the gateway appears on the bus: its native protocol, an NMEA 2000 node, or a J1939 "
      "ECU",
      [](auto& c) -> auto& { return c.can.profile; }));
  k.push_back(text_key(
      "can.interface", "--can", "SocketCAN interface",
      [](auto& c) -> auto& { return c.can.interface; }, IFNAMSIZ - 1));
  k.push_back(integer_key<std::uint8_t>(
      "can.node_id", "--node-id",
      "Node id, added to every message ID (0..15 with 11-bit IDs, 0..253 with 29-bit IDs)",
      [](auto& c) -> auto& { return c.can.node_id; }, 0, can::kMaxExtendedNodeId));
  {
    KeySpec s{"can.base_id",
              "--can-base-id",
              Kind::integer,
              "INT",
              "Base CAN ID of the native messages, decimal or 0x hex (unset: " +
                  hex(can::kDefaultStandardBaseId) + " with 11-bit IDs, " +
                  hex(can::kDefaultExtendedBaseId) + " with 29-bit IDs, as in the shipped DBC)",
              {},
              {}};
    // Alignment and the fit with node_id and the frame format are checked after all sources.
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto i = std::get<std::int64_t>(v);
      if (i < 0 || i > static_cast<std::int64_t>(CAN_EFF_MASK)) {
        return "out of range [0, " + hex(CAN_EFF_MASK) + "]";
      }
      c.can.base_id = static_cast<std::uint32_t>(i);
      return std::nullopt;
    };
    s.show = [](const C& c) { return c.can.base_id ? hex(*c.can.base_id) : std::string{}; };
    k.push_back(std::move(s));
  }
  k.push_back(bool_key(
      "can.extended_ids", "--extended-ids", "Use 29-bit CAN IDs",
      [](auto& c) -> auto& { return c.can.extended_ids; }));
  k.push_back(number_key(
      "can.command_budget_per_s", "--command-budget",
      "Commands and requests answered per second per sender after the burst; the excess is "
      "dropped and counted (0: unlimited)",
      [](auto& c) -> auto& { return c.can.command_budget_per_s; }, 0.0, 10000.0, false));
  k.push_back(integer_key<std::uint32_t>(
      "can.command_budget_burst", "--command-burst",
      "Commands and requests a sender may send at once before the per-second budget applies",
      [](auto& c) -> auto& { return c.can.command_budget_burst; }, 1, 10000));

  // [rates]
  auto rate = [&k](std::string name, std::string flag, std::string desc, double RateSettings::*m) {
    k.push_back(number_key(
        "rates." + name, std::move(flag),
        std::move(desc), [m](auto& c) -> auto& { return c.rates.*m; }, kMinRateHz, kMaxRateHz,
        false));
  };
  rate("compass_heading_hz", "--heading-rate", "CompassHeading rate, Hz",
       &RateSettings::compass_heading_hz);
  rate("compass_field_hz", "--field-rate", "CompassField rate, Hz",
       &RateSettings::compass_field_hz);
  rate("compass_field_raw_hz", "--raw-field-rate", "CompassFieldRaw rate, Hz",
       &RateSettings::compass_field_raw_hz);
  rate("calibration_status_active_hz", "--status-rate-active",
       "CalibrationStatus rate while a calibration runs, Hz",
       &RateSettings::calibration_status_active_hz);
  rate("calibration_status_idle_hz", "--status-rate-idle", "CalibrationStatus rate otherwise, Hz",
       &RateSettings::calibration_status_idle_hz);
  rate("gateway_health_hz", "--health-rate", "GatewayHealth rate, Hz",
       &RateSettings::gateway_health_hz);
  {
    KeySpec s{"rates.tx_mode",
              "--tx-mode",
              Kind::text,
              name_choices<TxMode>(),
              "When heading, attitude and field messages go out: on-sample (as soon as a sample "
              "is processed, at most at their rate) or schedule (a fixed tick at their rate). "
              "Unset: on-sample for the native and nmea2000 profiles, schedule for j1939",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto e = enum_from_name<TxMode>(std::get<std::string>(v));
      if (!e) return "not one of " + name_choices<TxMode>();
      c.rates.tx_mode = *e;
      return std::nullopt;
    };
    s.show = [](const C& c) {
      return c.rates.tx_mode ? in_quotes(name_of(*c.rates.tx_mode)) : std::string{};
    };
    k.push_back(std::move(s));
  }

  // [nmea2000]
  k.push_back(integer_key<std::uint8_t>(
      "nmea2000.preferred_address", "--n2k-address",
      "Source address to claim first (the last claimed one, kept, is tried before it)",
      [](auto& c) -> auto& { return c.nmea2000.preferred_address; }, 0, 252));
  {
    KeySpec s{"nmea2000.unique_number",
              "--n2k-unique-number",
              Kind::integer,
              "INT",
              "NAME unique number, 21 bits (unset: derived from /etc/machine-id and the serial "
              "device)",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto i = std::get<std::int64_t>(v);
      if (i < 0 || i > 0x1FFFFF) return std::string("out of range [0, 2097151]");
      c.nmea2000.unique_number = static_cast<std::uint32_t>(i);
      return std::nullopt;
    };
    s.show = [](const C& c) {
      return c.nmea2000.unique_number ? std::to_string(*c.nmea2000.unique_number) : std::string{};
    };
    k.push_back(std::move(s));
  }
  k.push_back(integer_key<std::uint16_t>(
      "nmea2000.manufacturer_code", "--n2k-manufacturer-code",
      "NAME manufacturer code, also in the proprietary PGNs (2046: unregistered)",
      [](auto& c) -> auto& { return c.nmea2000.manufacturer_code; }, 0, 2047));
  k.push_back(integer_key<std::uint8_t>(
      "nmea2000.device_instance", "--n2k-device-instance", "NAME device instance (8 bits)",
      [](auto& c) -> auto& { return c.nmea2000.device_instance; }, 0, 255));
  k.push_back(integer_key<std::uint8_t>(
      "nmea2000.system_instance", "--n2k-system-instance", "NAME system instance (4 bits)",
      [](auto& c) -> auto& { return c.nmea2000.system_instance; }, 0, 15));
  k.push_back(integer_key<std::uint8_t>(
      "nmea2000.device_function", "--n2k-device-function", "NAME device function",
      [](auto& c) -> auto& { return c.nmea2000.device_function; }, 0, 255));
  k.push_back(integer_key<std::uint8_t>(
      "nmea2000.device_class", "--n2k-device-class", "NAME device class (7 bits)",
      [](auto& c) -> auto& { return c.nmea2000.device_class; }, 0, 127));
  auto n2k_rate = [&k](std::string name, std::string flag, std::string desc,
                       double Nmea2000Settings::*m, double lo) {
    k.push_back(number_key(
        "nmea2000." + name, std::move(flag),
        std::move(desc), [m](auto& c) -> auto& { return c.nmea2000.*m; }, lo, kMaxRateHz, false));
  };
  n2k_rate("heading_hz", "--n2k-heading-rate", "127250 Vessel Heading rate, Hz",
           &Nmea2000Settings::heading_hz, kMinRateHz);
  n2k_rate("rate_of_turn_hz", "--n2k-rate-of-turn-rate", "127251 Rate of Turn rate, Hz",
           &Nmea2000Settings::rate_of_turn_hz, kMinRateHz);
  n2k_rate("attitude_hz", "--n2k-attitude-rate", "127257 Attitude rate, Hz",
           &Nmea2000Settings::attitude_hz, kMinRateHz);
  n2k_rate("variation_hz", "--n2k-variation-rate",
           "127258 Magnetic Variation rate, Hz (sent only with a known declination)",
           &Nmea2000Settings::variation_hz, kMinRateHz);
  n2k_rate("field_hz", "--n2k-field-rate", "Proprietary CompassField / CompassFieldRaw rate, Hz",
           &Nmea2000Settings::field_hz, kMinRateHz);
  n2k_rate("heartbeat_hz", "--n2k-heartbeat-rate", "126993 Heartbeat rate, Hz (1/60 = 60 s)",
           &Nmea2000Settings::heartbeat_hz, 1.0 / 655.0);
  k.push_back(enum_key<DisturbedHeading>(
      "nmea2000.disturbed_heading", "--n2k-disturbed-heading",
      "While the magnetic field is disturbed: 127250 heading (and the rate of turn and yaw from "
      "it) not available, or as measured",
      [](auto& c) -> auto& { return c.nmea2000.disturbed_heading; }));

  // [j1939]
  k.push_back(integer_key<std::uint8_t>(
      "j1939.preferred_address", "--j1939-address",
      "Source address to claim first (the last claimed one, kept, is tried before it)",
      [](auto& c) -> auto& { return c.j1939.preferred_address; }, 0, 253));
  {
    KeySpec s{"j1939.identity_number",
              "--j1939-identity-number",
              Kind::integer,
              "INT",
              "NAME identity number, 21 bits (unset: derived from /etc/machine-id and the serial "
              "device)",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto i = std::get<std::int64_t>(v);
      if (i < 0 || i > 0x1FFFFF) return std::string("out of range [0, 2097151]");
      c.j1939.identity_number = static_cast<std::uint32_t>(i);
      return std::nullopt;
    };
    s.show = [](const C& c) {
      return c.j1939.identity_number ? std::to_string(*c.j1939.identity_number) : std::string{};
    };
    k.push_back(std::move(s));
  }
  k.push_back(integer_key<std::uint16_t>(
      "j1939.manufacturer_code", "--j1939-manufacturer-code",
      "NAME manufacturer code, 11 bits (2046: unregistered)",
      [](auto& c) -> auto& { return c.j1939.manufacturer_code; }, 0, 2047));
  k.push_back(integer_key<std::uint8_t>(
      "j1939.industry_group", "--j1939-industry-group", "NAME industry group (3 bits)",
      [](auto& c) -> auto& { return c.j1939.industry_group; }, 0, 7));
  k.push_back(integer_key<std::uint8_t>(
      "j1939.vehicle_system", "--j1939-vehicle-system", "NAME vehicle system (7 bits)",
      [](auto& c) -> auto& { return c.j1939.vehicle_system; }, 0, 127));
  k.push_back(integer_key<std::uint8_t>(
      "j1939.vehicle_system_instance", "--j1939-vehicle-system-instance",
      "NAME vehicle system instance (4 bits)",
      [](auto& c) -> auto& { return c.j1939.vehicle_system_instance; }, 0, 15));
  k.push_back(integer_key<std::uint8_t>(
      "j1939.function", "--j1939-function", "NAME function (8 bits)",
      [](auto& c) -> auto& { return c.j1939.function; }, 0, 255));
  k.push_back(integer_key<std::uint8_t>(
      "j1939.function_instance", "--j1939-function-instance", "NAME function instance (5 bits)",
      [](auto& c) -> auto& { return c.j1939.function_instance; }, 0, 31));
  k.push_back(integer_key<std::uint8_t>(
      "j1939.ecu_instance", "--j1939-ecu-instance", "NAME ECU instance (3 bits)",
      [](auto& c) -> auto& { return c.j1939.ecu_instance; }, 0, 7));
  k.push_back(bool_key(
      "j1939.arbitrary_address_capable", "--j1939-arbitrary-address",
      "Move to another address (128..247) when the claim is lost",
      [](auto& c) -> auto& { return c.j1939.arbitrary_address_capable; }));
  k.push_back(bool_key(
      "j1939.accept_commanded_address", "--j1939-accept-commanded-address",
      "Obey PGN 65240 Commanded Address",
      [](auto& c) -> auto& { return c.j1939.accept_commanded_address; }));
  k.push_back(number_key(
      "j1939.vds_hz", "--j1939-vds-rate", "65256 Vehicle Direction/Speed rate, Hz",
      [](auto& c) -> auto& { return c.j1939.vds_hz; }, kMinRateHz, kMaxRateHz, false));
  k.push_back(number_key(
      "j1939.ssi_hz", "--j1939-ssi-rate", "61459 Slope Sensor Information rate, Hz",
      [](auto& c) -> auto& { return c.j1939.ssi_hz; }, kMinRateHz, kMaxRateHz, false));
  k.push_back(integer_key<std::uint32_t>(
      "j1939.calibration_stale_days", "--j1939-calibration-stale-days",
      "A calibration older than this raises the no-calibration DTC (0: never)",
      [](auto& c) -> auto& { return c.j1939.calibration_stale_days; }, 0, 36500));

  // [output]
  k.push_back(enum_key<can::HeadingReference>(
      "output.heading_reference", "--heading-reference",
      "Reference of the heading sent on CAN (true = magnetic + declination)",
      [](auto& c) -> auto& { return c.output.heading_reference; }));
  {
    KeySpec s{"output.declination_deg",
              "--declination",
              Kind::number,
              "NUMBER",
              "Magnetic declination, degrees, east positive (unset: not known)",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const double d = std::get<double>(v);
      if (auto why = check_range(d, -180.0, 180.0, false)) return why;
      c.output.declination_deg = d;
      return std::nullopt;
    };
    s.show = [](const C& c) {
      return c.output.declination_deg ? format_number(*c.output.declination_deg) : std::string{};
    };
    k.push_back(std::move(s));
  }
  k.push_back(enum_key<CompensationMethod>(
      "output.compensation", "--compensation",
      "Misalignment compensation: exact inverse or the paper's small-angle form",
      [](auto& c) -> auto& { return c.output.compensation; }));
  k.push_back(bool_key(
      "output.iron_correction", "--iron-correction",
      "Apply the calibration's in-plane hard/soft iron correction",
      [](auto& c) -> auto& { return c.output.iron_correction; }));
  k.push_back(bool_key(
      "output.raw_field", "--raw-field", "Send CompassFieldRaw (sensor-frame, uncompensated field)",
      [](auto& c) -> auto& { return c.output.raw_field; }));

  // [calibration]
  k.push_back(text_key(
      "calibration.file", "--calibration-file",
      "Durable calibration file (its previous version is kept as FILE.prev)",
      [](auto& c) -> auto& { return c.calibration.file; }, 4095));
  {
    KeySpec s{"calibration.timeout_s",
              "--calibration-timeout",
              Kind::integer,
              "INT",
              "Calibration timeout, s, when StartCalibration's Argument is 0",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto i = std::get<std::int64_t>(v);
      if (i < 1 || i > kMaxCalibrationTimeoutS) {
        return "out of range [1, " + std::to_string(kMaxCalibrationTimeoutS) + "]";
      }
      c.calibration.timeout = std::chrono::seconds(i);
      return std::nullopt;
    };
    s.show = [](const C& c) { return std::to_string(c.calibration.timeout.count()); };
    k.push_back(std::move(s));
  }
  k.push_back(number_key(
      "calibration.target_coverage_deg", "--target-coverage",
      "Swing coverage, degrees, at which a calibration finishes by itself",
      [](auto& c) -> auto& { return c.calibration.target_coverage_deg; }, 90.0, 360.0, false));
  k.push_back(integer_key<std::uint32_t>(
      "calibration.min_samples", "--min-samples",
      "Samples needed (with the target coverage) before a calibration finishes by itself",
      [](auto& c) -> auto& { return c.calibration.min_samples; },
      static_cast<std::int64_t>(calib::kMinSamples), kMaxSessionSamples));
  k.push_back(number_key(
      "calibration.max_angle_deg", "--max-angle",
      "Largest plausible |alpha| or |beta|, degrees (above: angles_out_of_range)",
      [](auto& c) -> auto& { return c.calibration.max_angle_deg; }, 0.0, 60.0, true));
  k.push_back(enum_key<calib::Method>(
      "calibration.method", "--calibration-method",
      "Estimator: one-step plane fit or the paper's iteration",
      [](auto& c) -> auto& { return c.calibration.method; }));
  {
    KeySpec s{"calibration.access_key",
              "--access-key",
              Kind::integer,
              "INT",
              "Key required in Argument of Commit/Revert (signed 32-bit; unset: none)",
              {},
              {}};
    s.set = [](C& c, const Value& v) -> std::optional<std::string> {
      const auto i = std::get<std::int64_t>(v);
      if (i < std::numeric_limits<std::int32_t>::min() ||
          i > std::numeric_limits<std::int32_t>::max()) {
        return "not a signed 32-bit integer";
      }
      c.calibration.access_key = static_cast<std::int32_t>(i);
      return std::nullopt;
    };
    // Never printed: --help must not show a configured key.
    s.show = [](const C&) { return std::string{}; };
    k.push_back(std::move(s));
  }
  k.push_back(bool_key(
      "calibration.allow_sensor_mode_switch", "--allow-mode-switch",
      "Switch an HMR3300 in heading mode to *M for a calibration and back",
      [](auto& c) -> auto& { return c.calibration.allow_sensor_mode_switch; }));

  // [log]
  k.push_back(enum_key<LogLevel>(
      "log.level", "--log-level", "Log level (stderr)",
      [](auto& c) -> auto& { return c.log.level; }));
  return k;
}

const std::vector<KeySpec>& specs() {
  static const std::vector<KeySpec> s = make_specs();
  return s;
}

// ---- sources ------------------------------------------------------------------------------

std::string_view kind_noun(Kind k) {
  switch (k) {
    case Kind::integer:
      return "an integer";
    case Kind::number:
      return "a number";
    case Kind::boolean:
      return "true or false";
    case Kind::text:
      return "a string";
    case Kind::text_list:
      return "an array of strings";
  }
  return "a value";
}

// The value of a TOML node for a key of kind `k`, or nothing when the TOML type does not fit.
std::optional<Value> from_toml(const toml::node& node, Kind k) {
  switch (k) {
    case Kind::integer:
      if (auto v = node.value_exact<std::int64_t>()) return Value{*v};
      return std::nullopt;
    case Kind::number:
      if (node.is_integer()) return Value{static_cast<double>(*node.value_exact<std::int64_t>())};
      if (auto v = node.value_exact<double>(); v && std::isfinite(*v)) return Value{*v};
      return std::nullopt;
    case Kind::boolean:
      if (auto v = node.value_exact<bool>()) return Value{*v};
      return std::nullopt;
    case Kind::text:
      if (auto v = node.value_exact<std::string>()) return Value{*v};
      return std::nullopt;
    case Kind::text_list: {
      const toml::array* a = node.as_array();
      if (a == nullptr) return std::nullopt;
      std::vector<std::string> items;
      for (const toml::node& item : *a) {
        auto v = item.value_exact<std::string>();
        if (!v) return std::nullopt;
        items.push_back(std::move(*v));
      }
      return Value{std::move(items)};
    }
  }
  return std::nullopt;
}

std::optional<Value> from_text(std::string_view text, Kind k) {
  switch (k) {
    case Kind::integer:
      if (auto v = parse_integer(text)) return Value{*v};
      return std::nullopt;
    case Kind::number:
      if (auto v = parse_finite_number(text)) return Value{*v};
      return std::nullopt;
    case Kind::boolean:
      if (auto v = parse_boolean(text)) return Value{*v};
      return std::nullopt;
    case Kind::text:
      return Value{std::string(text)};
    case Kind::text_list:
      break;  // from_flag_values(): a list comes from every use of its flag
  }
  return std::nullopt;
}

// A repeatable flag's values as the list they give; one empty value is the empty list, so
// that the command line can clear a list the file sets.
Value from_flag_values(const std::vector<std::string>& values) {
  if (values.size() == 1 && values.front().empty()) return Value{std::vector<std::string>{}};
  return Value{values};
}

std::string node_text(const toml::node& node) {
  std::ostringstream os;
  if (node.is_table()) return "a table";
  node.visit([&os](const auto& n) { os << n; });
  return os.str();
}

std::string position(const std::string& file, const toml::source_region& r) {
  return file + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

const KeySpec* find_spec(std::string_view key) {
  for (const auto& s : specs()) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

// Where each key's value came from ("FILE:line:col" or "--flag"), for messages about
// combinations of keys; a key absent here has its default.
using Origins = std::map<std::string, std::string>;

void apply_file(const std::string& file, GatewayConfig& cfg, Origins& origins,
                std::vector<std::string>& errors) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::is_regular_file(status)) {
    errors.push_back(
        file + ": cannot be read: " + (ec ? ec.message() : std::string("not a regular file")));
    return;
  }
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    errors.push_back(position(file, e.source()) + ": " + std::string(e.description()));
    return;
  } catch (const std::exception& e) {
    errors.push_back(file + ": cannot be read: " + e.what());
    return;
  }
  for (const auto& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    const auto* table = section_node.as_table();
    if (table == nullptr) {
      errors.push_back(position(file, section_node.source()) + ": unknown key '" + section +
                       "' (every key belongs to a section such as [serial])");
      continue;
    }
    for (const auto& [name_key, node] : *table) {
      const std::string key = section + "." + std::string(name_key.str());
      const KeySpec* spec = find_spec(key);
      const std::string where = position(file, node.source());
      if (spec == nullptr) {
        errors.push_back(where + ": unknown key '" + key + "'");
        continue;
      }
      const auto value = from_toml(node, spec->kind);
      if (!value) {
        errors.push_back(where + ": " + key + " = " + node_text(node) + ": expected " +
                         std::string(kind_noun(spec->kind)));
        continue;
      }
      if (auto why = spec->set(cfg, *value)) {
        errors.push_back(where + ": " + key + " = " + node_text(node) + ": " + *why);
      } else {
        origins[key] = where;
      }
    }
  }
}

// "key = value (from FILE:line:col)" for the keys of a combined check.
std::string describe(const GatewayConfig& cfg, const Origins& origins,
                     std::initializer_list<const char*> keys) {
  std::string out;
  for (const char* key : keys) {
    const KeySpec* spec = find_spec(key);
    if (!out.empty()) out += ", ";
    std::string shown = spec->show(cfg);
    if (shown.empty()) shown = "unset";
    const auto o = origins.find(key);
    out += std::string(key) + " = " + shown + " (" +
           (o == origins.end() ? std::string("default") : "from " + o->second) + ")";
  }
  return out;
}

// Checks that involve several keys, after every source has been applied.
void check_combined(const GatewayConfig& cfg, const Origins& origins,
                    std::vector<std::string>& errors) {
  if (auto why = can::validate(id_scheme(cfg.can))) {
    errors.push_back(describe(cfg, origins, {"can.base_id", "can.node_id", "can.extended_ids"}) +
                     ": " + *why);
  }
  if (cfg.rates.calibration_status_idle_hz > cfg.rates.calibration_status_active_hz) {
    errors.push_back(
        describe(cfg, origins,
                 {"rates.calibration_status_idle_hz", "rates.calibration_status_active_hz"}) +
        ": the idle rate must not exceed the active rate");
  }
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) {
    if (!out.empty()) out += '\n';
    out += l;
  }
  return out;
}

std::string group_of(const std::string& key) {
  const std::string section = key.substr(0, key.find('.'));
  static const std::map<std::string, std::string> titles{{"serial", "Serial"},
                                                         {"can", "CAN"},
                                                         {"rates", "Rates"},
                                                         {"output", "Output"},
                                                         {"calibration", "Calibration"},
                                                         {"nmea2000", "NMEA 2000"},
                                                         {"log", "Log"}};
  const auto t = titles.find(section);
  return (t == titles.end() ? section : t->second) + " ([" + section + "] in the file)";
}

}  // namespace

ConfigOutcome load_config(int argc, const char* const* argv) {
  CLI::App app{
      "compass-gateway: electronic compass (serial) to CAN gateway with installation "
      "misalignment compensation",
      "compass-gateway"};
  return load_config(app, argc, argv);
}

ConfigOutcome load_config(CLI::App& app, int argc, const char* const* argv) {
  std::string config_file;
  app.add_option("--config", config_file,
                 "TOML configuration file; command-line options override its keys")
      ->type_name("FILE");
  app.set_version_flag("--version", std::string("compass-gateway ") + CGW_VERSION);
  app.footer(
      "Precedence: built-in defaults < --config FILE < command line. Every option also has a "
      "key in the file (shown in brackets). A bad value exits with status 2. "
      "See docs/configuration.md.");

  const GatewayConfig defaults{};
  // One text slot per key (a list of texts for a list key); CLI11 only stores the text, our
  // parsers convert and check it so that the command line and the file accept exactly the same
  // values.
  struct Slot {
    const KeySpec* spec;
    std::unique_ptr<std::string> text;
    std::unique_ptr<std::vector<std::string>> texts;  // Kind::text_list
    CLI::Option* option;
  };
  std::vector<Slot> slots;
  for (const auto& spec : specs()) {
    Slot slot{&spec, nullptr, nullptr, nullptr};
    const std::string help = spec.description + " [" + spec.key + "]";
    if (spec.kind == Kind::text_list) {
      slot.texts = std::make_unique<std::vector<std::string>>();
      // One value per use of the flag: a command may contain spaces, never a separator.
      slot.option = app.add_option(spec.flag, *slot.texts, help)->expected(1)->take_all();
    } else {
      slot.text = std::make_unique<std::string>();
      slot.option = app.add_option(spec.flag, *slot.text, help);
    }
    slot.option->type_name(spec.type)->group(group_of(spec.key));
    const std::string default_text = spec.show(defaults);
    if (!default_text.empty()) slot.option->default_str(default_text);
    slots.push_back(std::move(slot));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    return InformationRequested{app.help()};
  } catch (const CLI::CallForAllHelp&) {
    return InformationRequested{app.help("", CLI::AppFormatMode::All)};
  } catch (const CLI::CallForVersion&) {
    return InformationRequested{app.version() + "\n"};
  } catch (const CLI::ParseError& e) {
    return ConfigError{std::string("command line: ") + e.what()};
  }

  GatewayConfig cfg = defaults;
  std::vector<std::string> errors;
  Origins origins;
  if (!config_file.empty()) apply_file(config_file, cfg, origins, errors);

  for (const Slot& slot : slots) {
    if (slot.option->count() == 0) continue;
    const KeySpec& spec = *slot.spec;
    std::optional<Value> value;
    std::string where;
    if (slot.texts) {
      for (const auto& t : *slot.texts)
        where += spec.flag + " " + quoted_escaped(t) + " ";
      where += "(" + spec.key + ")";
      value = from_flag_values(*slot.texts);
    } else {
      where = spec.flag + " " + *slot.text + " (" + spec.key + ")";
      value = from_text(*slot.text, spec.kind);
    }
    if (!value) {
      errors.push_back(where + ": expected " + std::string(kind_noun(spec.kind)));
      continue;
    }
    if (auto why = spec.set(cfg, *value)) {
      errors.push_back(where + ": " + *why);
    } else {
      origins[spec.key] = spec.flag;
    }
  }
  check_combined(cfg, origins, errors);
  if (!errors.empty()) return ConfigError{join_lines(errors)};
  return cfg;
}

std::vector<ConfigKeyInfo> config_keys() {
  const GatewayConfig defaults{};
  std::vector<ConfigKeyInfo> out;
  for (const auto& s : specs()) {
    out.push_back({s.key, s.flag, s.type, s.show(defaults), s.description});
  }
  return out;
}

}  // namespace cgw::gateway
