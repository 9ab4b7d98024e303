// The gateway's calibration and magnetic-field data as NMEA 2000 manufacturer-proprietary
// single-frame PGNs, carrying the native protocol's typed messages (can/messages.hpp: same
// fields, units -- deg, %, uT -- and enum tables), laid out by the NMEA 2000 catalog
// (can/nmea2000/n2k_catalog.hpp):
//
//   CalibrationCommand     61184 to the gateway          GatewayCommandMsg       priority 6
//   CalibrationCommandAck  61184 to the command's sender GatewayCommandAckMsg    priority 6
//   CalibrationStatus      65285 (0xFF05) broadcast      CalibrationStatusMsg    priority 6
//   CalibrationResult      65286 (0xFF06) broadcast      CalibrationResultMsg    priority 6
//   CalibrationResultSigma 65288 (0xFF08) broadcast      (its sigmas, again quality/active)
//   CompassField           65281 (0xFF01) broadcast      CompassFieldMsg         priority 3
//   CompassFieldRaw        65282 (0xFF02) broadcast      CompassFieldRawMsg      priority 3
//
// Every frame starts with the proprietary header (manufacturer code, 2 reserved bits, industry
// code 4 = Marine); the manufacturer code is configuration (default 2046, an unregistered
// placeholder: a commercial product needs its own code from the NMEA). Decoders return nullopt
// for another manufacturer or industry code, another PGN, DLC != 8, remote and error frames.
// The field messages carry no Counter (no room; the native one does); it decodes as 0. The
// CalibrationStatus fields are narrower than the native ones (CoverageDeg in 0.1 deg). Pure and
// noexcept.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <linux/can.h>

#include "can/messages.hpp"
#include "can/nmea2000/n2k_catalog.hpp"
#include "can/nmea2000/n2k_codec.hpp"

namespace cgw::can::n2k {

// Commands go to route.destination (the gateway), acks to the command's source.
can_frame encode(const GatewayCommandMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;
can_frame encode(const GatewayCommandAckMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;
can_frame encode(const CalibrationStatusMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;
// Two frames: [0] CalibrationResult (65286), [1] CalibrationResultSigma (65288); send both.
std::array<can_frame, 2> encode(
    const CalibrationResultMsg& m, const N2kRoute& r,
    std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;
can_frame encode(const CompassFieldMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;
can_frame encode(const CompassFieldRawMsg& m, const N2kRoute& r,
                 std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;

template <class M>
std::optional<Received<M>> decode_proprietary(
    const can_frame& f, std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;

// A well-formed CalibrationCommand to any address (the gateway uses decode_calibration_command).
template <>
std::optional<Received<GatewayCommandMsg>> decode_proprietary(const can_frame&,
                                                              std::uint16_t) noexcept;
template <>
std::optional<Received<GatewayCommandAckMsg>> decode_proprietary(const can_frame&,
                                                                 std::uint16_t) noexcept;
template <>
std::optional<Received<CalibrationStatusMsg>> decode_proprietary(const can_frame&,
                                                                 std::uint16_t) noexcept;
template <>
std::optional<Received<CompassFieldMsg>> decode_proprietary(const can_frame&,
                                                            std::uint16_t) noexcept;
template <>
std::optional<Received<CompassFieldRawMsg>> decode_proprietary(const can_frame&,
                                                               std::uint16_t) noexcept;

// The two halves of a CalibrationResultMsg: 65286 gives alpha, beta, quality, active (sigmas
// nullopt); 65288 gives the sigmas, quality, active (alpha, beta nullopt).
std::optional<Received<CalibrationResultMsg>> decode_calibration_result(
    const can_frame& f, std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;
std::optional<Received<CalibrationResultMsg>> decode_calibration_result_sigma(
    const can_frame& f, std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;

// The gateway's view of a received frame, as the native decode_gateway_command: a frame on PGN
// 61184 addressed to `gateway_address` whose header has our manufacturer code and the Marine
// industry code is a command; it is malformed (and must still be answered, to id.source) when
// its DLC is not 8 or its Sequence is not available. A remote frame on 61184 to us carries no
// header to check: it is answered as remote_frame too (NMEA 2000 never uses remote frames, so
// only a broken or probing tool sends one). Frames shorter than 2 bytes, other PGNs,
// destinations, manufacturer or industry codes and error frames are not_a_command.
struct N2kCommandDecode {
  CommandDecode decode{};  // status + the fields the frame carried
  N2kId id{};              // whom to answer: id.source (valid when decode.is_command())
};
N2kCommandDecode decode_calibration_command(
    const can_frame& f, std::uint8_t gateway_address,
    std::uint16_t manufacturer_code = kDefaultManufacturerCode) noexcept;

}  // namespace cgw::can::n2k
