// The gateway's settings as one value: what the TOML file (--config) and the command line set,
// already validated (gateway/config/config_loader.hpp builds it). Every member has the default
// that docs/configuration.md and gateway/compass-gateway.example.toml document; with the
// defaults the gateway uses exactly the CAN IDs of the shipped DBC.
//
// Units are in the member names or types: rates in Hz, angles in degrees (user-facing settings),
// durations as std::chrono types, the magnetometer scale in microtesla per device unit.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "calib/estimator_options.hpp"
#include "can/id_scheme.hpp"
#include "can/message_catalog.hpp"
#include "can/protocol_enums.hpp"
#include "gateway/serial/heading_source.hpp"
#include "gateway/serial/hmr3300_parser.hpp"
#include "gateway/serial/protocol.hpp"

namespace cgw::gateway {

// The serial protocols, with the simulator's names (compass-sim --protocol), and the order of
// the two tilt fields in an HMR3300 *H line: the serial input's own types, so the settings go
// to the reader's ParserConfig unchanged.
using SerialProtocol = serial::Protocol;
using PitchRollOrder = serial::TiltOrder;

// How the misalignment is removed: the exact inverse M^T (default) or the seed paper's
// small-angle form (valid only for about +-20 arc-minutes; docs/conventions.md).
enum class CompensationMethod : std::uint8_t { exact, small_angle };

enum class LogLevel : std::uint8_t { trace, debug, info, warn, error, critical, off };

// Limits of a calibration session, shared by the configuration checks and the session.
inline constexpr std::int64_t kMaxCalibrationTimeoutS = 3600;
inline constexpr std::uint32_t kMaxSessionSamples = 50000;
// serial.init_commands: at most this many commands of at most this many bytes each; with the
// CR LF the reader appends, a command is at most NMEA 0183's 82 characters.
inline constexpr std::size_t kMaxInitCommands = 16;
inline constexpr std::size_t kMaxInitCommandBytes = 80;

struct SerialSettings {
  std::string device = "/dev/ttyUSB0";
  int baud = 19200;
  SerialProtocol protocol = SerialProtocol::hmr3300;
  PitchRollOrder pitch_roll_order = PitchRollOrder::pitch_roll;
  // Microtesla per unit the device sends (HMR3300 *M counts, XDR/CCD values, OS5000 values);
  // unset: the parser's documented default (serial::Hmr3300Options, NmeaOptions, Os5000Options).
  std::optional<double> magnetometer_scale_uT;
  std::chrono::milliseconds no_data_timeout{1000};
  bool accept_missing_checksum = false;  // NMEA sentences without *hh
  // Which heading sentences are used on a line with several (a multiplexer):
  // serial::HeadingSourceLock, "auto" (first seen) by default.
  serial::HeadingSourceSetting heading_source;
  // Identity of the physical compass recorded in the calibration file; empty: the device path.
  std::string sensor_id;
  // Command lines sent to the device after every (re)connect, in order, each with CR LF
  // appended (serial::ReaderConfig::init_sequence). Printable ASCII, see kMaxInitCommands.
  std::vector<std::string> init_commands;

  friend bool operator==(const SerialSettings&, const SerialSettings&) = default;
};

// How the gateway appears on the bus (gateway/profiles/): its own native protocol, as an
// NMEA 2000 node (docs/nmea2000.md), or as a J1939 ECU (docs/j1939.md).
enum class ProfileKind : std::uint8_t { native, nmea2000, j1939 };

struct CanSettings {
  ProfileKind profile = ProfileKind::native;
  std::string interface = "can0";
  std::uint8_t node_id = 0;
  // Unset: the default base of the frame format (can/id_scheme.hpp), which the shipped DBC uses.
  std::optional<std::uint32_t> base_id;
  bool extended_ids = false;
  // Per-sender budget for frames the gateway answers (commands, requests), every profile
  // (gateway/profiles/command_budget.hpp): answers per second after a burst; 0 = unlimited.
  double command_budget_per_s = 50.0;
  std::uint32_t command_budget_burst = 20;

  friend bool operator==(const CanSettings&, const CanSettings&) = default;
};

// The identifier plan these settings select (validated by the loader with can::validate).
constexpr can::IdScheme id_scheme(const CanSettings& s) noexcept {
  can::IdScheme scheme = can::default_scheme(s.extended_ids, s.node_id);
  if (s.base_id) scheme.base_id = *s.base_id;
  return scheme;
}

// A message's default rate: the catalog's cycle time (GenMsgCycleTime of the shipped DBC).
constexpr double catalog_rate_hz(can::MessageKind kind, bool fast = false) noexcept {
  const auto& spec = can::message_spec(kind);
  return 1000.0 / static_cast<double>(fast ? spec.fast_cycle_time_ms : spec.cycle_time_ms);
}

// When the data messages (heading, attitude, field) go out (docs/can-protocol.md "When data
// messages are sent"): on_sample = as soon as a sample is processed, at most at the message's
// rate, with a not-available frame at its nominal period when no sample came; schedule = on a
// fixed tick at the message's rate (a sample waits up to one period).
enum class TxMode : std::uint8_t { on_sample, schedule };

// Transmission rates of the periodic messages. CalibrationResult and GatewayCommandAck are sent
// on events, not periodically, so they have no rate. With tx_mode on_sample the data messages'
// rates are maxima.
struct RateSettings {
  double compass_heading_hz = catalog_rate_hz(can::MessageKind::compass_heading);
  double compass_field_hz = catalog_rate_hz(can::MessageKind::compass_field);
  double compass_field_raw_hz = catalog_rate_hz(can::MessageKind::compass_field_raw);
  // While a calibration collects or computes, and otherwise.
  double calibration_status_active_hz = catalog_rate_hz(can::MessageKind::calibration_status, true);
  double calibration_status_idle_hz = catalog_rate_hz(can::MessageKind::calibration_status);
  double gateway_health_hz = catalog_rate_hz(can::MessageKind::gateway_health);
  // Unset: the profile's default (tx_mode_of).
  std::optional<TxMode> tx_mode;

  friend bool operator==(const RateSettings&, const RateSettings&) = default;
};

struct OutputSettings {
  can::HeadingReference heading_reference = can::HeadingReference::magnetic;
  // East positive; unset: not known (no magnetic <-> true conversion, NMEA 2000 variation
  // unknown). SetDeclination sets it at run time.
  std::optional<double> declination_deg;
  CompensationMethod compensation = CompensationMethod::exact;
  bool iron_correction = false;  // apply the committed in-plane hard/soft iron correction
  bool raw_field = true;         // send CompassFieldRaw

  friend bool operator==(const OutputSettings&, const OutputSettings&) = default;
};

struct CalibrationSettings {
  std::filesystem::path file = "/var/lib/compass-gateway/calibration.json";
  std::chrono::seconds timeout{300};   // StartCalibration with Argument 0
  double target_coverage_deg = 360.0;  // auto-finish when reached (with min_samples)
  std::uint32_t min_samples = 60;
  double max_angle_deg = calib::kMaxAngleDeg;  // |alpha|, |beta| above: angles_out_of_range
  calib::Method method = calib::Method::plane;
  std::optional<std::int32_t> access_key;  // required in Argument of Commit/Revert when set
  bool allow_sensor_mode_switch = true;    // HMR3300 *H -> *M for the session and back

  friend bool operator==(const CalibrationSettings&, const CalibrationSettings&) = default;
};

// [nmea2000]: the NAME, the address and the rates of the NMEA 2000 profile (docs/nmea2000.md).
// NAME fields keep their NMEA 2000 names; the defaults make a heading sensor (device class 40
// "Steering and Control surfaces", function 160 "Heading Sensors"), industry group Marine,
// arbitrary-address capable.
inline constexpr std::uint16_t kUnregisteredManufacturerCode = 2046;
// What 127250 (and the 127251 rate of turn and the 127257 yaw computed from it) carry while the
// field disturbance detector flags the sample (docs/nmea2000.md "While the field is
// disturbed"): NMEA 2000 has no quality field there, so not_available sends the standard's
// "data not available" and the receivers see a heading loss; measured sends the heading as
// measured.
enum class DisturbedHeading : std::uint8_t { not_available, measured };
struct Nmea2000Settings {
  std::uint8_t preferred_address = 35;  // 0..252; the last claimed address, kept, wins over it
  // 21 bits; unset: derived from /etc/machine-id and the serial device (stable across restarts).
  std::optional<std::uint32_t> unique_number;
  // 11 bits. 2046 is no registered company: a commercial product needs its own code from NMEA.
  std::uint16_t manufacturer_code = kUnregisteredManufacturerCode;
  std::uint8_t device_instance = 0;  // 8 bits: lower 3 = ECU instance, upper 5 = function inst.
  std::uint8_t system_instance = 0;  // 4 bits
  std::uint8_t device_function = 160;
  std::uint8_t device_class = 40;    // 7 bits
  double heading_hz = 10.0;          // 127250
  double rate_of_turn_hz = 10.0;     // 127251
  double attitude_hz = 1.0;          // 127257
  double variation_hz = 1.0;         // 127258, only with a known declination
  double field_hz = 10.0;            // proprietary CompassField / CompassFieldRaw
  double heartbeat_hz = 1.0 / 60.0;  // 126993
  // The heading window of the rate-of-turn estimate (gateway/pipeline/rate_of_turn.hpp).
  std::chrono::milliseconds rate_of_turn_window{500};
  DisturbedHeading disturbed_heading = DisturbedHeading::not_available;

  friend bool operator==(const Nmea2000Settings&, const Nmea2000Settings&) = default;
};

// [j1939]: the NAME, the address and the rates of the J1939 profile (docs/j1939.md). The native
// messages it also sends keep their [rates].
struct J1939Settings {
  std::uint8_t preferred_address = 128;  // 0..253; the last claimed address, kept, wins over it
  std::optional<std::uint32_t> identity_number;  // 21 bits; unset: derived as for NMEA 2000
  std::uint16_t manufacturer_code = kUnregisteredManufacturerCode;  // 11 bits
  std::uint8_t industry_group = 0;             // 3 bits: 0 global, 1 on-highway, 2 agriculture, ...
  std::uint8_t vehicle_system = 0;             // 7 bits
  std::uint8_t vehicle_system_instance = 0;    // 4 bits
  std::uint8_t function = 130;                 // 8 bits
  std::uint8_t function_instance = 0;          // 5 bits
  std::uint8_t ecu_instance = 0;               // 3 bits
  bool arbitrary_address_capable = true;       // may move to another address in 128..247
  bool accept_commanded_address = false;       // obey PGN 65240 Commanded Address
  double vds_hz = 10.0;                        // 65256 Vehicle Direction/Speed
  double ssi_hz = 10.0;                        // 61459 Slope Sensor Information
  std::uint32_t calibration_stale_days = 365;  // older: the "no calibration" DTC; 0 = never

  friend bool operator==(const J1939Settings&, const J1939Settings&) = default;
};

struct LogSettings {
  LogLevel level = LogLevel::info;

  friend bool operator==(const LogSettings&, const LogSettings&) = default;
};

struct GatewayConfig {
  SerialSettings serial;
  CanSettings can;
  RateSettings rates;
  OutputSettings output;
  CalibrationSettings calibration;
  Nmea2000Settings nmea2000;
  J1939Settings j1939;
  LogSettings log;

  friend bool operator==(const GatewayConfig&, const GatewayConfig&) = default;
};

// The data messages' transmit mode: as configured, else the profile's default. Native and NMEA
// 2000 send on sample (latency is what a heading consumer cares about; a display fed at a fixed
// tick shows not-available whenever the compass's clock and ours drift apart); J1939 keeps the
// fixed repetition rate its PGN definitions give (65256, 61459: 100 ms), which J1939 receivers
// time out against.
constexpr TxMode tx_mode_of(const GatewayConfig& c) noexcept {
  if (c.rates.tx_mode) return *c.rates.tx_mode;
  return c.can.profile == ProfileKind::j1939 ? TxMode::schedule : TxMode::on_sample;
}

}  // namespace cgw::gateway
