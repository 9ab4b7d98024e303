// The J1939 profile: the gateway as a compass ECU on a truck, bus or machine network
// (docs/j1939.md). It speaks through the kernel's J1939 stack (TransportKind::j1939), which does
// the transport protocol (BAM for a DM1 with several DTCs) and NAME-based address tracking; the
// address claim itself is can/netmgmt's machine, shared with the NMEA 2000 profile. Pure.
//
//   65256 VDS        prio 6, 10 Hz  Compass Bearing (SPN 165), Pitch (SPN 583); speed/altitude n/a
//   61459 SSI        prio 3, 10 Hz  pitch, roll, pitch rate, figures of merit, compensated, latency
//   65226 DM1        prio 6,  1 Hz  lamps + active DTCs (gateway/profiles/dtc_tracker.hpp), the
//                                   conditions re-evaluated for each one
//   65227 DM2        on request     previously active DTCs with their occurrence counts
//   0xFF40.. (PropB) the native messages (CompassHeading, CompassField, CompassFieldRaw,
//                    CalibrationStatus, CalibrationResult, GatewayHealth, GatewayCounters,
//                    GatewayDrops, CompassIntegrity) in their native layout; CompassIntegrity's
//                    three pages every second, a page at once when its state changes, the
//                    Disturbance page every 200 ms while the field is disturbed
//   DTCs also for the integrity conditions (mount shift, estimates disagree, field disturbed):
//                    evaluated with every DM1 and at once when the monitors change state
//   61184 (PropA)    GatewayCommand in (from any source address, to us), GatewayCommandAck out
//                    (to the sender): Proprietary B cannot be addressed, Proprietary A can
//   60928, 59904, 59392, 65240 (when allowed): network management
//
// Everything leaves from the claimed address; a lost claim moves every PGN to the new address
// with no restart (the stack sends from whatever address our NAME holds).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "can/j1939/j1939_message.hpp"
#include "can/netmgmt/address_claimer.hpp"
#include "gateway/config/gateway_config.hpp"
#include "gateway/pipeline/data_tx.hpp"
#include "gateway/pipeline/integrity_messages.hpp"
#include "gateway/pipeline/output_messages.hpp"
#include "gateway/pipeline/rate_of_turn.hpp"
#include "gateway/pipeline/tx_schedule.hpp"
#include "gateway/profiles/dtc_tracker.hpp"
#include "gateway/profiles/integrity_pages.hpp"
#include "gateway/profiles/make_profile.hpp"
#include "gateway/profiles/network_profile.hpp"
#include "gateway/profiles/profile_support.hpp"

namespace cgw::gateway::profiles {

std::uint64_t j1939_ecu_name(const J1939Settings& s, std::string_view stable_identity) noexcept;

class J1939Profile final : public NetworkProfile {
 public:
  J1939Profile(const GatewayConfig& config, const ProfileContext& context, Clock::time_point start);

  std::string_view name() const noexcept override { return "j1939"; }
  TransportKind transport() const noexcept override { return TransportKind::j1939; }
  std::uint64_t j1939_name() const noexcept override { return name_; }
  std::vector<std::uint32_t> j1939_receive_pgns() const override;
  std::vector<can_filter> receive_filters() const override { return {}; }

  void start(Clock::time_point now, ProfileOutput& out) override;
  void on_frame(const can::ReceivedFrame&, Clock::time_point, ProfileOutput&) override {}
  std::optional<std::uint16_t> answer_source(
      const can::j1939::J1939Message& m) const noexcept override;
  void on_j1939(const can::j1939::J1939Message& m, Clock::time_point now,
                ProfileOutput& out) override;
  void on_sample(const CarrierOutputs& o, Clock::time_point now, ProfileOutput& out) override;
  void on_integrity(const IntegrityReport& r, const IntegrityChanges& c, Clock::time_point now,
                    ProfileOutput& out) override;
  void on_tick(const GatewaySnapshot& g, Clock::time_point now, ProfileOutput& out) override;
  Clock::time_point next_wakeup() const noexcept override;
  void on_ack(const SendAck& a, ProfileOutput& out) override;
  void on_status(const PublishStatus& s, ProfileOutput& out) override;
  void on_result(const PublishResult& r, ProfileOutput& out) override;
  std::string describe() const override;

  const can::netmgmt::AddressClaimer& claimer() const noexcept { return claimer_; }
  const DtcTracker& dtcs() const noexcept { return dtcs_; }

 private:
  enum class Pgn : std::uint32_t {
    vds = 65256,
    ssi = 61459,
    dm1 = 65226,
    dm2 = 65227,
    compass_heading = 0xFF40,
    compass_field = 0xFF41,
    compass_field_raw = 0xFF42,
    calibration_status = 0xFF45,
    calibration_result = 0xFF46,
    gateway_health = 0xFF47,
    gateway_counters = 0xFF48,
    gateway_drops = 0xFF49,
    compass_integrity = 0xFF4A,
  };

  void run_claimer(const can::netmgmt::ClaimEvent& e, Clock::time_point now, ProfileOutput& out);
  void on_request(std::uint32_t pgn, std::uint8_t requester, std::uint8_t destination,
                  Clock::time_point now, ProfileOutput& out);
  void send_pgn(std::uint32_t pgn, const GatewaySnapshot& g, std::uint8_t to, Clock::time_point now,
                ProfileOutput& out);
  void send(std::uint32_t pgn, std::uint8_t priority, std::uint8_t destination,
            std::span<const std::uint8_t> payload, ProfileOutput& out) const;
  void send_dm(bool previously_active, std::uint32_t pgn, std::uint8_t to, ProfileOutput& out);
  void send_integrity(const IntegrityReport& r, IntegrityPages pages, Clock::time_point now,
                      ProfileOutput& out);
  // The fault conditions of the snapshot into conditions_, then the DTCs.
  void update_faults(const GatewaySnapshot& g, ProfileOutput& out);
  // The DTCs from conditions_ with the integrity conditions `ic`; true when the active set
  // changed (logged).
  bool update_dtcs(const IntegrityConditions& ic, ProfileOutput& out);

  std::uint64_t name_;
  std::uint32_t stale_days_;
  can::netmgmt::AddressClaimer claimer_;
  BasicTxSchedule<std::uint32_t> tx_;  // health, counters, DM1; the data PGNs are data_'s
  BasicDataTx<std::uint32_t> data_;
  std::optional<CarrierOutputs> sample_;  // the sample being sent on arrival
  OutputMessages outputs_;
  RateOfTurn pitch_rate_;
  DtcTracker dtcs_;
  // The conditions of the last check: on_integrity changes only the integrity ones.
  DtcTracker::Conditions conditions_{};
  // The last DM1 sent because the active set changed between two periodic ones (at most one a
  // second, as J1939-73 recommends for intermittent faults; the periodic DM1 carries the rest).
  std::optional<Clock::time_point> change_dm1_at_;
  DisturbancePageCycle disturbance_pages_;
  std::uint64_t frames_dropped_seen_ = 0;
  bool dropped_seen_valid_ = false;
  HealthCounts health_;
  std::array<std::optional<SampleKey>, 2> last_used_{};  // VDS, SSI: freshness
  std::uint8_t reply_to_ = 0xFF;
  std::optional<PublishStatus> last_status_;
  std::optional<PublishResult> last_result_;
  std::optional<GatewaySnapshot> last_snapshot_;
};

}  // namespace cgw::gateway::profiles
