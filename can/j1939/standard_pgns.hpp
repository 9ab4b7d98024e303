// The standard J1939 PGNs the gateway sends, as typed values with their payload encoders and
// decoders: 65256 Vehicle Direction/Speed (VDS) and 61459 Slope Sensor Information (SSI), as SAE
// J1939-71 lays them out (can/j1939/j1939_catalog.hpp). Units are in the names: deg (bearing
// clockwise from north, pitch nose up, roll right side down positive), deg/s, ms. std::nullopt is
// the parameter's not-available value on the wire; a received error, reserved or not-available
// value (e.g. any 0xFExx / 0xFFxx of a 2-byte parameter) also decodes as nullopt. The bearing is
// reduced to [0, 360) before encoding; any other value outside its J1939 range is sent as not
// available (VDS pitch -200..301.99 deg; SSI angles and rate -64..64.51; latency 0..125 ms).
// Pure and noexcept.
//
// Payload-level: the kernel's J1939 stack sends and receives payloads. A payload shorter than 8
// bytes is not the PGN (nullopt); a longer one is read for the parameters defined here.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "can/j1939/j1939_enums.hpp"

namespace cgw::can::j1939 {

// 65256 (0xFEE8), priority 6. Navigation-based speed (SPN 517) and altitude (SPN 580) are always
// sent as not available: the gateway knows neither.
struct VehicleDirectionSpeed {
  std::optional<double> compass_bearing_deg{};  // SPN 165, 1/128 deg; [0, 360) sent
  std::optional<double> pitch_deg{};            // SPN 583, 1/128 deg, offset -200

  friend bool operator==(const VehicleDirectionSpeed&, const VehicleDirectionSpeed&) = default;
};

// 61459 (0xF013), priority 3.
struct SlopeSensorInformation {
  std::optional<double> pitch_deg{};                            // SPN 3318, 0.002 deg, offset -64
  std::optional<double> roll_deg{};                             // SPN 3319
  std::optional<double> pitch_rate_deg_s{};                     // SPN 3322, 0.002 deg/s, offset -64
  FigureOfMerit pitch_fom = FigureOfMerit::not_available;       // SPN 3323
  FigureOfMerit roll_fom = FigureOfMerit::not_available;        // SPN 3324
  FigureOfMerit pitch_rate_fom = FigureOfMerit::not_available;  // SPN 3325
  std::optional<bool> compensated{};   // SPN 3326 Pitch and Roll Compensated; nullopt: n/a or error
  std::optional<double> latency_ms{};  // SPN 3327, 0.5 ms

  friend bool operator==(const SlopeSensorInformation&, const SlopeSensorInformation&) = default;
};

std::array<std::uint8_t, 8> encode(const VehicleDirectionSpeed& m) noexcept;
std::array<std::uint8_t, 8> encode(const SlopeSensorInformation& m) noexcept;

std::optional<VehicleDirectionSpeed> decode_vehicle_direction_speed(
    std::span<const std::uint8_t> payload) noexcept;
std::optional<SlopeSensorInformation> decode_slope_sensor_information(
    std::span<const std::uint8_t> payload) noexcept;

}  // namespace cgw::can::j1939
