#include "can/nmea2000/standard_pgns.hpp"

#include "can/nmea2000/n2k_frame_builder.hpp"

namespace cgw::can::n2k {
namespace {

using detail::angle_pm_pi;
using detail::as_physical;
using detail::FrameBuilder;
using detail::FrameReader;
using detail::heading_0_2pi;

constexpr auto kHeading = N2kMessageKind::vessel_heading;
constexpr std::size_t kHdgSid = n2k_signal_index(kHeading, "SID");
constexpr std::size_t kHdgHeading = n2k_signal_index(kHeading, "Heading");
constexpr std::size_t kHdgDeviation = n2k_signal_index(kHeading, "Deviation");
constexpr std::size_t kHdgVariation = n2k_signal_index(kHeading, "Variation");
constexpr std::size_t kHdgReference = n2k_signal_index(kHeading, "Reference");

constexpr auto kRot = N2kMessageKind::rate_of_turn;
constexpr std::size_t kRotSid = n2k_signal_index(kRot, "SID");
constexpr std::size_t kRotRate = n2k_signal_index(kRot, "Rate");

constexpr auto kAtt = N2kMessageKind::attitude;
constexpr std::size_t kAttSid = n2k_signal_index(kAtt, "SID");
constexpr std::size_t kAttYaw = n2k_signal_index(kAtt, "Yaw");
constexpr std::size_t kAttPitch = n2k_signal_index(kAtt, "Pitch");
constexpr std::size_t kAttRoll = n2k_signal_index(kAtt, "Roll");

constexpr auto kVar = N2kMessageKind::magnetic_variation;
constexpr std::size_t kVarSid = n2k_signal_index(kVar, "SID");
constexpr std::size_t kVarSource = n2k_signal_index(kVar, "Source");
constexpr std::size_t kVarAge = n2k_signal_index(kVar, "AgeOfService");
constexpr std::size_t kVarVariation = n2k_signal_index(kVar, "Variation");

constexpr auto kHb = N2kMessageKind::heartbeat;
constexpr std::size_t kHbInterval = n2k_signal_index(kHb, "DataTransmitOffset");
constexpr std::size_t kHbSequence = n2k_signal_index(kHb, "SequenceCounter");
constexpr std::size_t kHbController1 = n2k_signal_index(kHb, "Controller1State");
constexpr std::size_t kHbController2 = n2k_signal_index(kHb, "Controller2State");
constexpr std::size_t kHbEquipment = n2k_signal_index(kHb, "EquipmentStatus");

constexpr auto kAck = N2kMessageKind::iso_acknowledgement;
constexpr std::size_t kAckControl = n2k_signal_index(kAck, "Control");
constexpr std::size_t kAckGroupFunction = n2k_signal_index(kAck, "GroupFunction");
constexpr std::size_t kAckPgn = n2k_signal_index(kAck, "PGN");

constexpr auto kReq = N2kMessageKind::iso_request;
constexpr std::size_t kReqPgn = n2k_signal_index(kReq, "PGN");

bool length_ok(N2kMessageKind kind, std::span<const std::uint8_t> payload) noexcept {
  return accepts_length(n2k_message_spec(kind), payload.size());
}

}  // namespace

can_frame encode(const VesselHeading& m, const N2kRoute& r) noexcept {
  return FrameBuilder<kHeading>()
      .set(kHdgSid, as_physical(m.sid))
      .set(kHdgHeading, heading_0_2pi(m.heading_rad))
      .set(kHdgDeviation, angle_pm_pi(m.deviation_rad))
      .set(kHdgVariation, angle_pm_pi(m.variation_rad))
      .set(kHdgReference, as_physical(m.reference))
      .build(r);
}

can_frame encode(const RateOfTurn& m, const N2kRoute& r) noexcept {
  return FrameBuilder<kRot>().set(kRotSid, as_physical(m.sid)).set(kRotRate, m.rate_rad_s).build(r);
}

can_frame encode(const Attitude& m, const N2kRoute& r) noexcept {
  return FrameBuilder<kAtt>()
      .set(kAttSid, as_physical(m.sid))
      .set(kAttYaw, angle_pm_pi(m.yaw_rad))
      .set(kAttPitch, m.pitch_rad)
      .set(kAttRoll, angle_pm_pi(m.roll_rad))
      .build(r);
}

can_frame encode(const MagneticVariation& m, const N2kRoute& r) noexcept {
  return FrameBuilder<kVar>()
      .set(kVarSid, as_physical(m.sid))
      .set(kVarSource, as_physical(m.source))
      .set(kVarAge, as_physical(m.age_of_service_days))
      .set(kVarVariation, angle_pm_pi(m.variation_rad))
      .build(r);
}

can_frame encode(const Heartbeat& m, const N2kRoute& r) noexcept {
  const std::optional<double> interval_s =
      m.interval_ms ? std::optional<double>(*m.interval_ms / 1000.0) : std::nullopt;
  return FrameBuilder<kHb>()
      .set(kHbInterval, interval_s)
      .set(kHbSequence, as_physical(m.sequence_counter))
      .set(kHbController1, as_physical(m.controller1_state))
      .set(kHbController2, as_physical(m.controller2_state))
      .set(kHbEquipment, as_physical(m.equipment_status))
      .build(r);
}

can_frame encode(const IsoAcknowledgement& m, const N2kRoute& r) noexcept {
  return FrameBuilder<kAck>()
      .set(kAckControl, as_physical(m.control))
      .set(kAckGroupFunction, as_physical(m.group_function))
      .set(kAckPgn, static_cast<double>(m.pgn))
      .build(r);
}

can_frame encode(const IsoRequest& m, const N2kRoute& r) noexcept {
  return FrameBuilder<kReq>().set(kReqPgn, static_cast<double>(m.pgn)).build(r);
}

can_frame encode(const IsoAddressClaim& m, const N2kRoute& r) noexcept {
  can_frame f{};
  f.can_id = to_can_id(id_for(kPgnIsoAddressClaim, kPriorityIsoNetwork, r));
  f.len = CAN_MAX_DLEN;
  for (std::size_t i = 0; i < CAN_MAX_DLEN; ++i)
    f.data[i] = static_cast<__u8>(m.name >> (8 * i));
  return f;
}

template <>
std::optional<VesselHeading> decode_payload(std::span<const std::uint8_t> p) noexcept {
  if (!length_ok(kHeading, p)) return std::nullopt;
  const FrameReader<kHeading> rd(p);
  return VesselHeading{.sid = rd.integer<std::uint8_t>(kHdgSid),
                       .heading_rad = rd.value(kHdgHeading),
                       .deviation_rad = rd.value(kHdgDeviation),
                       .variation_rad = rd.value(kHdgVariation),
                       .reference = rd.enumeration<DirectionReference>(kHdgReference)};
}

template <>
std::optional<RateOfTurn> decode_payload(std::span<const std::uint8_t> p) noexcept {
  if (!length_ok(kRot, p)) return std::nullopt;
  const FrameReader<kRot> rd(p);
  return RateOfTurn{.sid = rd.integer<std::uint8_t>(kRotSid), .rate_rad_s = rd.value(kRotRate)};
}

template <>
std::optional<Attitude> decode_payload(std::span<const std::uint8_t> p) noexcept {
  if (!length_ok(kAtt, p)) return std::nullopt;
  const FrameReader<kAtt> rd(p);
  return Attitude{.sid = rd.integer<std::uint8_t>(kAttSid),
                  .yaw_rad = rd.value(kAttYaw),
                  .pitch_rad = rd.value(kAttPitch),
                  .roll_rad = rd.value(kAttRoll)};
}

template <>
std::optional<MagneticVariation> decode_payload(std::span<const std::uint8_t> p) noexcept {
  if (!length_ok(kVar, p)) return std::nullopt;
  const FrameReader<kVar> rd(p);
  return MagneticVariation{.sid = rd.integer<std::uint8_t>(kVarSid),
                           .source = rd.enumeration<MagneticVariationSource>(kVarSource),
                           .age_of_service_days = rd.integer<std::uint16_t>(kVarAge),
                           .variation_rad = rd.value(kVarVariation)};
}

template <>
std::optional<Heartbeat> decode_payload(std::span<const std::uint8_t> p) noexcept {
  if (!length_ok(kHb, p)) return std::nullopt;
  const FrameReader<kHb> rd(p);
  const auto interval = rd.integer<std::uint32_t>(kHbInterval);
  return Heartbeat{
      .interval_ms = interval ? std::optional<std::uint32_t>(*interval * 10u) : std::nullopt,
      .sequence_counter = rd.integer<std::uint8_t>(kHbSequence),
      .controller1_state = rd.enumeration<ControllerState>(kHbController1),
      .controller2_state = rd.enumeration<ControllerState>(kHbController2),
      .equipment_status = rd.enumeration<EquipmentStatus>(kHbEquipment)};
}

template <>
std::optional<IsoAcknowledgement> decode_payload(std::span<const std::uint8_t> p) noexcept {
  if (!length_ok(kAck, p)) return std::nullopt;
  const FrameReader<kAck> rd(p);
  return IsoAcknowledgement{.control = rd.enumeration<IsoControl>(kAckControl),
                            .group_function = rd.integer<std::uint8_t>(kAckGroupFunction),
                            .pgn = static_cast<std::uint32_t>(rd.raw(kAckPgn))};
}

template <>
std::optional<IsoRequest> decode_payload(std::span<const std::uint8_t> p) noexcept {
  if (!length_ok(kReq, p)) return std::nullopt;
  const FrameReader<kReq> rd(p);
  return IsoRequest{.pgn = static_cast<std::uint32_t>(rd.raw(kReqPgn))};
}

template <>
std::optional<IsoAddressClaim> decode_payload(std::span<const std::uint8_t> p) noexcept {
  if (p.size() != CAN_MAX_DLEN) return std::nullopt;
  std::uint64_t name = 0;
  for (std::size_t i = 0; i < CAN_MAX_DLEN; ++i)
    name |= std::uint64_t{p[i]} << (8 * i);
  return IsoAddressClaim{name};
}

}  // namespace cgw::can::n2k
