// The native profile: the gateway's own protocol (docs/can-protocol.md, dbc/compass_gateway.dbc)
// — 11-bit IDs by default or J1939-shaped 29-bit IDs, a node id instead of a claimed address,
// no network management. Its message table is the native catalog (can/message_catalog.hpp) and
// the periodic schedule (gateway/pipeline/tx_schedule.hpp) over it. With 29-bit IDs commands
// come from any source address to our node and each ack goes back to the sender of the command
// it answers (J1939 Proprietary A, can/id_scheme.hpp). Pure (see network_profile.hpp).
#pragma once

#include <cstdint>

#include "can/id_scheme.hpp"
#include "gateway/config/gateway_config.hpp"
#include "gateway/pipeline/data_tx.hpp"
#include "gateway/pipeline/integrity_messages.hpp"
#include "gateway/pipeline/output_messages.hpp"
#include "gateway/pipeline/tx_schedule.hpp"
#include "gateway/profiles/integrity_pages.hpp"
#include "gateway/profiles/network_profile.hpp"
#include "gateway/profiles/profile_support.hpp"

namespace cgw::gateway::profiles {

class NativeProfile final : public NetworkProfile {
 public:
  NativeProfile(const GatewayConfig& config, Clock::time_point start);

  std::string_view name() const noexcept override { return "native"; }
  std::vector<can_filter> receive_filters() const override;
  void start(Clock::time_point now, ProfileOutput& out) override;
  void on_frame(const can::ReceivedFrame& f, Clock::time_point now, ProfileOutput& out) override;
  std::optional<std::uint16_t> answer_source(const can::ReceivedFrame& f) const noexcept override;
  void on_sample(const CarrierOutputs& o, Clock::time_point now, ProfileOutput& out) override;
  void on_integrity(const IntegrityReport& r, const IntegrityChanges& c, Clock::time_point now,
                    ProfileOutput& out) override;
  void on_tick(const GatewaySnapshot& g, Clock::time_point now, ProfileOutput& out) override;
  Clock::time_point next_wakeup() const noexcept override;
  void on_ack(const SendAck& a, ProfileOutput& out) override;
  void on_status(const PublishStatus& s, ProfileOutput& out) override;
  void on_result(const PublishResult& r, ProfileOutput& out) override;
  std::string describe() const override;

  const can::IdScheme& ids() const noexcept { return ids_; }

 private:
  void send_health(const GatewaySnapshot& g, ProfileOutput& out);
  void send_integrity(const IntegrityReport& r, IntegrityPages pages, Clock::time_point now,
                      ProfileOutput& out);
  // CompassHeading, CompassField or CompassFieldRaw, fresh or not-available.
  void send_data(can::MessageKind k, can::SensorState state, ProfileOutput& out);

  can::IdScheme ids_;
  TxSchedule tx_;  // health and counters; the data messages are data_'s
  BasicDataTx<can::MessageKind> data_;
  OutputMessages outputs_;
  HealthCounts health_;
  DisturbancePageCycle disturbance_cycle_;
  // 29-bit: the sender of the command the session answers next. The session answers each
  // command at once (one event in, one SendAck out, in order), so the last sender is the one.
  std::uint8_t reply_to_ = can::kDefaultToolAddress;
};

// The native CalibrationResult of a session report (all not-available without one); shared with
// the profiles that carry the native messages on other identifiers.
can::CalibrationResultMsg result_message(const PublishResult& r) noexcept;
can::CalibrationStatusMsg status_message(const PublishStatus& s) noexcept;
can::GatewayCommandAckMsg ack_message(const SendAck& a) noexcept;
// The cumulative counters of the snapshot, reduced modulo 2^32 / 2^16 as the messages carry them.
can::GatewayCountersMsg counters_message(const GatewaySnapshot& g) noexcept;
can::GatewayDropsMsg drops_message(const GatewaySnapshot& g) noexcept;
// The session event of a decoded native command frame (Command, or MalformedCommand).
SessionEvent session_event(const can::CommandDecode& d) noexcept;

}  // namespace cgw::gateway::profiles
