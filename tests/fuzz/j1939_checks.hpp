// What the J1939 fuzz targets check on one parameter group (PGN, addresses, payload), as the
// gateway's J1939 profile receives it from the kernel's stack and compass-decode after BAM
// reassembly: every payload decoder of can/j1939/ runs on it, and what decodes must re-encode to
// a payload that decodes again (DM1/DM2: to the same message).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "can/j1939/diagnostics.hpp"
#include "can/j1939/j1939_codec.hpp"
#include "can/j1939/j1939_id.hpp"
#include "can/j1939/native_payloads.hpp"
#include "can/j1939/standard_pgns.hpp"
#include "can/j1939/tp_bam_assembler.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace cgw::fuzz {

template <class M>
void native_roundtrip(std::span<const std::uint8_t> payload) {
  namespace j = can::j1939;
  const std::optional<M> m = j::decode_native<M>(payload);
  if (!m) return;
  CGW_FUZZ_CHECK(payload.size() == 8);
  CGW_FUZZ_CHECK(j::decode_native<M>(j::native_payload(*m)).has_value());
}

inline void check_j1939_payload(const can::j1939::J1939Id& id,
                                std::span<const std::uint8_t> payload) {
  namespace j = can::j1939;
  native_roundtrip<can::CompassHeadingMsg>(payload);
  native_roundtrip<can::CompassFieldMsg>(payload);
  native_roundtrip<can::CompassFieldRawMsg>(payload);
  native_roundtrip<can::CalibrationStatusMsg>(payload);
  native_roundtrip<can::CalibrationResultMsg>(payload);
  native_roundtrip<can::GatewayHealthMsg>(payload);
  native_roundtrip<can::GatewayCommandAckMsg>(payload);
  native_roundtrip<can::GatewayCommandMsg>(payload);

  // The profile's command path: never not_a_command or remote_frame (the caller routed it).
  const can::CommandDecode d = j::decode_native_command(payload);
  CGW_FUZZ_CHECK(d.status == can::CommandFrameStatus::ok ||
                 d.status == can::CommandFrameStatus::wrong_length ||
                 d.status == can::CommandFrameStatus::sequence_not_available);
  if (d.status == can::CommandFrameStatus::ok) CGW_FUZZ_CHECK(d.command.sequence.has_value());

  if (const auto vds = j::decode_vehicle_direction_speed(payload)) {
    CGW_FUZZ_CHECK(finite_or_absent(vds->compass_bearing_deg) && finite_or_absent(vds->pitch_deg));
    CGW_FUZZ_CHECK(j::decode_vehicle_direction_speed(j::encode(*vds)).has_value());
  }
  if (const auto ssi = j::decode_slope_sensor_information(payload)) {
    CGW_FUZZ_CHECK(finite_or_absent(ssi->pitch_deg) && finite_or_absent(ssi->roll_deg) &&
                   finite_or_absent(ssi->pitch_rate_deg_s) && finite_or_absent(ssi->latency_ms));
    CGW_FUZZ_CHECK(j::decode_slope_sensor_information(j::encode(*ssi)).has_value());
  }
  if (const auto dm = j::decode_dm(payload)) {
    CGW_FUZZ_CHECK(dm->dtc_count <= j::kMaxDtcs);
    std::array<std::uint8_t, j::kMaxDmBytes> buffer{};
    const std::size_t n = j::encode_dm(*dm, buffer);
    CGW_FUZZ_CHECK(n == j::dm_length(*dm));
    CGW_FUZZ_CHECK(j::decode_dm(std::span<const std::uint8_t>(buffer.data(), n)) == dm);
  }
  (void)j::parse_tp_cm(payload);

  // The catalog codec on whatever message these addresses make of the PGN, seen from the
  // default gateway address and from either address of the group.
  for (const std::uint8_t gateway : {j::kDefaultGatewayAddress, id.destination, id.source}) {
    const j::J1939MessageSpec* spec = j::identify(id, gateway);
    if (spec == nullptr || !j::accepts_length(*spec, payload.size())) continue;
    const can::DecodedSignals s = j::decode_signals(*spec, payload);
    for (const can::SignalValue& v : s.view())
      CGW_FUZZ_CHECK(finite_or_absent(v.value()));
  }
}

}  // namespace cgw::fuzz
