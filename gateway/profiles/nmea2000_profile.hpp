// The NMEA 2000 profile: the gateway as a heading sensor on a vessel backbone (docs/nmea2000.md).
// Pure (see network_profile.hpp). Its message table:
//
//   127250 Vessel Heading     prio 2, 10 Hz  heading, deviation known but not applied, variation
//                                            (the declination, when known), reference as it is
//   127251 Rate of Turn       prio 2, 10 Hz  gateway/pipeline/rate_of_turn.hpp
//   127257 Attitude           prio 3,  1 Hz  yaw, pitch, roll of the carrier
//   127258 Magnetic Variation prio 7,  1 Hz  only with a known declination, source Manual
//   126993 Heartbeat          prio 7, 60 s
//   65281/65282 (proprietary) prio 3, 10 Hz  CompassField / CompassFieldRaw
//   61184 (proprietary)       commands in, acks out (to the sender)
//   65285/65286/65288 (prop.) CalibrationStatus, CalibrationResult, CalibrationResultSigma
//   on request: 60928, 126996 Product Information, 126464 PGN lists, and every PGN above;
//   59392 NAK for a request addressed to us for anything else.
//
// While the field disturbance detector flags a sample, its heading (127250, with the deviation),
// the rate of turn from it (127251) and the yaw (127257) go as "data not available" with
// nmea2000.disturbed_heading = not-available (the default): 127250 has no quality field, and a
// receiver that gets a number steers by it (docs/nmea2000.md "While the field is disturbed").
//
// Network management: the address-claim machine of can/netmgmt, fed with received claims and
// requests. Data, acks and answers go out only from a claimed address (after its 250 ms); while
// there is none, commands are not taken (nobody could be answered) and nothing but claims is
// sent. Frames of one sample share a SID. Angles leave in radians (the codec's resolution:
// 0.0001 rad).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "can/netmgmt/address_claimer.hpp"
#include "can/nmea2000/fast_packet.hpp"
#include "can/nmea2000/n2k_codec.hpp"
#include "gateway/config/gateway_config.hpp"
#include "gateway/pipeline/data_tx.hpp"
#include "gateway/pipeline/rate_of_turn.hpp"
#include "gateway/pipeline/tx_schedule.hpp"
#include "gateway/profiles/make_profile.hpp"
#include "gateway/profiles/network_profile.hpp"

namespace cgw::gateway::profiles {

// The NAME the [nmea2000] settings describe (unique number derived from `stable_identity` when
// not configured).
std::uint64_t nmea2000_name(const Nmea2000Settings& s, std::string_view stable_identity) noexcept;

class Nmea2000Profile final : public NetworkProfile {
 public:
  Nmea2000Profile(const GatewayConfig& config, const ProfileContext& context,
                  Clock::time_point start);

  std::string_view name() const noexcept override { return "nmea2000"; }
  std::vector<can_filter> receive_filters() const override;
  void start(Clock::time_point now, ProfileOutput& out) override;
  void on_frame(const can::ReceivedFrame& f, Clock::time_point now, ProfileOutput& out) override;
  std::optional<std::uint16_t> answer_source(const can::ReceivedFrame& f) const noexcept override;
  void on_sample(const CarrierOutputs& o, Clock::time_point now, ProfileOutput& out) override;
  void on_tick(const GatewaySnapshot& g, Clock::time_point now, ProfileOutput& out) override;
  Clock::time_point next_wakeup() const noexcept override;
  void on_ack(const SendAck& a, ProfileOutput& out) override;
  void on_status(const PublishStatus& s, ProfileOutput& out) override;
  void on_result(const PublishResult& r, ProfileOutput& out) override;
  std::string describe() const override;

  std::uint64_t own_name() const noexcept { return name_; }
  const can::netmgmt::AddressClaimer& claimer() const noexcept { return claimer_; }

  // The PGNs this node transmits and receives (126464), sorted.
  static std::span<const std::uint32_t> transmit_pgns() noexcept;
  static std::span<const std::uint32_t> receive_pgns() noexcept;

 private:
  void run_claimer(const can::netmgmt::ClaimEvent& e, Clock::time_point now, ProfileOutput& out);
  void on_request(std::uint32_t pgn, std::uint8_t requester, std::uint8_t destination,
                  const GatewaySnapshot* g, Clock::time_point now, ProfileOutput& out);
  // Sends PGN `pgn` now (periodic or on request); `to` is the requester for addressed PGNs.
  void send_pgn(std::uint32_t pgn, const GatewaySnapshot& g, std::uint8_t to, Clock::time_point now,
                ProfileOutput& out);
  can::n2k::N2kRoute route(std::uint8_t destination = 0xFF) const noexcept;
  // The latest outputs if PGN `pgn` has not carried them yet (freshness per PGN).
  const CarrierOutputs* take_fresh(std::uint32_t pgn, const GatewaySnapshot& g) noexcept;
  std::size_t slot(std::uint32_t pgn) const noexcept;
  // The heading of `o` is not to be sent (disturbed, and disturbed_heading = not-available).
  bool heading_withheld(const CarrierOutputs& o) const noexcept;

  std::uint16_t manufacturer_code_;
  bool raw_field_;
  DisturbedHeading disturbed_heading_;
  std::uint64_t name_;
  std::string software_version_;
  std::string serial_code_;
  can::netmgmt::AddressClaimer claimer_;
  BasicTxSchedule<std::uint32_t> tx_;  // variation, heartbeat; the data PGNs are data_'s
  BasicDataTx<std::uint32_t> data_;
  std::optional<CarrierOutputs> sample_;  // the sample being sent on arrival
  can::n2k::FastPacketEncoder fast_packets_;
  RateOfTurn rate_of_turn_;
  std::optional<can::HeadingReference> rate_reference_;
  bool rate_withheld_ = false;  // the newest sample's heading is withheld: so is the rate

  // SID: one per sample, 0..252 then 0; the PGNs computed from one sample carry the same.
  std::uint8_t sid_ = 0;
  std::optional<SampleKey> sid_sample_;
  std::array<std::optional<SampleKey>, 8> last_used_{};

  std::uint8_t heartbeat_sequence_ = 0;
  std::uint8_t reply_to_ = 0xFF;  // source address of the command being answered
  std::optional<PublishStatus> last_status_;
  std::optional<PublishResult> last_result_;
  std::optional<GatewaySnapshot> last_snapshot_;
};

}  // namespace cgw::gateway::profiles
