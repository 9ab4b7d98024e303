// The standard single-frame NMEA 2000 PGNs the gateway sends or reads, as typed values with their
// encoders and decoders: 127250 Vessel Heading, 127251 Rate of Turn, 127257 Attitude, 127258
// Magnetic Variation, 126993 Heartbeat and the ISO 11783 network messages 59392 Acknowledgement,
// 59904 Request and 60928 Address Claim. Layouts, resolutions and default priorities are
// canboat's (can/nmea2000/n2k_catalog.hpp). Units are in the names: rad (heading clockwise from
// north, pitch bow up, roll starboard down positive), rad/s, ms, days. std::nullopt is the
// field's not-available value on the wire; a received "error" value also decodes as nullopt.
// Angles are reduced before encoding (heading to [0, 2 pi), the signed ones to [-pi, pi]);
// other values outside canboat's range are sent as not available. Pure and noexcept.
//
// Decoding: decode<M>(frame) checks the identifier (PGN, extended data frame) and the length and
// returns the message with its N2kId; decode_payload<M>(bytes) reads the data bytes only.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include <linux/can.h>

#include "can/nmea2000/n2k_codec.hpp"
#include "can/nmea2000/n2k_enums.hpp"
#include "can/nmea2000/n2k_id.hpp"

namespace cgw::can::n2k {

// 127250, priority 2, every 100 ms.
struct VesselHeading {
  static constexpr std::uint32_t kPgn = kPgnVesselHeading;
  std::optional<std::uint8_t> sid{};      // 0..252, ties PGNs of one sample together
  std::optional<double> heading_rad{};    // [0, 2 pi), clockwise from north per `reference`
  std::optional<double> deviation_rad{};  // east positive; nullopt when heading is corrected
  std::optional<double> variation_rad{};  // east positive (declination)
  DirectionReference reference = DirectionReference::magnetic;

  friend bool operator==(const VesselHeading&, const VesselHeading&) = default;
};

// 127251, priority 2, every 100 ms.
struct RateOfTurn {
  static constexpr std::uint32_t kPgn = kPgnRateOfTurn;
  std::optional<std::uint8_t> sid{};
  std::optional<double> rate_rad_s{};  // clockwise positive, 3.125e-8 rad/s steps, |r| <= 67.1

  friend bool operator==(const RateOfTurn&, const RateOfTurn&) = default;
};

// 127257, priority 3, every 1000 ms (canboat).
struct Attitude {
  static constexpr std::uint32_t kPgn = kPgnAttitude;
  std::optional<std::uint8_t> sid{};
  std::optional<double> yaw_rad{};    // [-pi, pi]
  std::optional<double> pitch_rad{};  // bow up positive
  std::optional<double> roll_rad{};   // starboard down positive, [-pi, pi]

  friend bool operator==(const Attitude&, const Attitude&) = default;
};

// 127258, priority 7, every 1000 ms.
struct MagneticVariation {
  static constexpr std::uint32_t kPgn = kPgnMagneticVariation;
  std::optional<std::uint8_t> sid{};
  MagneticVariationSource source = MagneticVariationSource::manual;
  std::optional<std::uint16_t> age_of_service_days{};  // the date it is valid from: days since
                                                       // 1970-01-01 (canboat DATE), 0..65532
  std::optional<double> variation_rad{};               // east positive

  friend bool operator==(const MagneticVariation&, const MagneticVariation&) = default;
};

// 126993, priority 7, every 60 s.
struct Heartbeat {
  static constexpr std::uint32_t kPgn = kPgnHeartbeat;
  std::optional<std::uint32_t> interval_ms = 60000;  // sent in 10 ms steps, up to 655320
  std::optional<std::uint8_t> sequence_counter{};    // 0..252 then 0
  ControllerState controller1_state = ControllerState::error_active;
  ControllerState controller2_state = ControllerState::not_available;
  EquipmentStatus equipment_status = EquipmentStatus::operational;

  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

// The heartbeat's rolling counter: 0..252 then 0.
constexpr std::uint8_t next_heartbeat_sequence(std::uint8_t c) noexcept {
  return c >= 252 ? std::uint8_t{0} : static_cast<std::uint8_t>(c + 1);
}

// 59392, PDU1 (to the requester or global), priority 6.
struct IsoAcknowledgement {
  static constexpr std::uint32_t kPgn = kPgnIsoAcknowledgement;
  IsoControl control = IsoControl::nak;
  std::optional<std::uint8_t> group_function{};  // nullopt (0xFF) unless acknowledging one
  std::uint32_t pgn = 0;                         // the PGN it answers for, 18 bits

  friend bool operator==(const IsoAcknowledgement&, const IsoAcknowledgement&) = default;
};

// 59904, PDU1 (to one address or global), priority 6, 3 data bytes (3..8 accepted).
struct IsoRequest {
  static constexpr std::uint32_t kPgn = kPgnIsoRequest;
  std::uint32_t pgn = 0;  // requested PGN

  friend bool operator==(const IsoRequest&, const IsoRequest&) = default;
};

// 60928, PDU1 (normally to global), priority 6: the 64-bit NAME, little-endian on the wire. Its
// fields (unique number, manufacturer, function, class, ...) are can/netmgmt's business.
struct IsoAddressClaim {
  static constexpr std::uint32_t kPgn = kPgnIsoAddressClaim;
  std::uint64_t name = 0;

  friend bool operator==(const IsoAddressClaim&, const IsoAddressClaim&) = default;
};

// Default priorities (canboat).
inline constexpr std::uint8_t kPriorityVesselHeading = 2;
inline constexpr std::uint8_t kPriorityRateOfTurn = 2;
inline constexpr std::uint8_t kPriorityAttitude = 3;
inline constexpr std::uint8_t kPriorityMagneticVariation = 7;
inline constexpr std::uint8_t kPriorityHeartbeat = 7;
inline constexpr std::uint8_t kPriorityIsoNetwork = 6;  // 59392, 59904, 60928

can_frame encode(const VesselHeading& m, const N2kRoute& r) noexcept;
can_frame encode(const RateOfTurn& m, const N2kRoute& r) noexcept;
can_frame encode(const Attitude& m, const N2kRoute& r) noexcept;
can_frame encode(const MagneticVariation& m, const N2kRoute& r) noexcept;
can_frame encode(const Heartbeat& m, const N2kRoute& r) noexcept;
can_frame encode(const IsoAcknowledgement& m, const N2kRoute& r) noexcept;
can_frame encode(const IsoRequest& m, const N2kRoute& r) noexcept;  // DLC 3
can_frame encode(const IsoAddressClaim& m, const N2kRoute& r) noexcept;

// From the data bytes alone: nullopt when the length is wrong (8 bytes; IsoRequest 3..8).
template <class M>
std::optional<M> decode_payload(std::span<const std::uint8_t> payload) noexcept;

template <>
std::optional<VesselHeading> decode_payload(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<RateOfTurn> decode_payload(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<Attitude> decode_payload(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<MagneticVariation> decode_payload(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<Heartbeat> decode_payload(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<IsoAcknowledgement> decode_payload(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<IsoRequest> decode_payload(std::span<const std::uint8_t>) noexcept;
template <>
std::optional<IsoAddressClaim> decode_payload(std::span<const std::uint8_t>) noexcept;

// From a frame: nullopt unless it is an extended data frame of M::kPgn with M's length.
template <class M>
std::optional<Received<M>> decode(const can_frame& f) noexcept {
  const auto id = parse_can_id(f.can_id);
  if (!id || id->pgn != M::kPgn) return std::nullopt;
  const auto m = decode_payload<M>(payload_of_frame(f));
  if (!m) return std::nullopt;
  return Received<M>{*id, *m};
}

}  // namespace cgw::can::n2k
