// Fuzzes the NMEA 2000 single-frame decoders (can/nmea2000/: identifiers, standard and proprietary
// PGNs, commands, catalog codec, compass-decode --profile nmea2000) with arbitrary frames: decoded
// messages re-encode to frames that decode again; identifiers survive parse -> to_can_id.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "can/nmea2000/n2k_codec.hpp"
#include "can/nmea2000/n2k_id.hpp"
#include "can/nmea2000/proprietary.hpp"
#include "can/nmea2000/standard_pgns.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/compass-decode/n2k_frame_text.hpp"

namespace {

using namespace cgw::can;
using namespace cgw::can::n2k;
using cgw::fuzz::finite_or_absent;

bool finite(const VesselHeading& m) {
  return finite_or_absent(m.heading_rad) && finite_or_absent(m.deviation_rad) &&
         finite_or_absent(m.variation_rad);
}
bool finite(const RateOfTurn& m) {
  return finite_or_absent(m.rate_rad_s);
}
bool finite(const Attitude& m) {
  return finite_or_absent(m.yaw_rad) && finite_or_absent(m.pitch_rad) &&
         finite_or_absent(m.roll_rad);
}
bool finite(const MagneticVariation& m) {
  return finite_or_absent(m.variation_rad);
}
bool finite(const CalibrationStatusMsg& m) {
  return finite_or_absent(m.progress_pct) && finite_or_absent(m.coverage_deg);
}
bool finite(const CompassFieldMsg& m) {
  return finite_or_absent(m.x_body_uT) && finite_or_absent(m.y_body_uT) &&
         finite_or_absent(m.z_body_uT);
}
bool finite(const CompassFieldRawMsg& m) {
  return finite_or_absent(m.x_sensor_uT) && finite_or_absent(m.y_sensor_uT) &&
         finite_or_absent(m.z_sensor_uT);
}
bool finite(const CalibrationResultMsg& m) {
  return finite_or_absent(m.alpha_deg) && finite_or_absent(m.beta_deg) &&
         finite_or_absent(m.sigma_alpha_deg) && finite_or_absent(m.sigma_beta_deg);
}
template <class M>
bool finite(const M&) {
  return true;  // no floating-point fields
}

// The route a decoded message came by, to send it again the same way.
N2kRoute route_of(const N2kId& id) {
  return N2kRoute{.source = id.source, .destination = id.destination, .priority = id.priority};
}

template <class M>
void standard(const can_frame& f) {
  (void)decode_payload<M>(cgw::fuzz::frame_bytes(f));
  const auto r = decode<M>(f);
  if (!r) return;
  CGW_FUZZ_CHECK(finite(r->message));
  CGW_FUZZ_CHECK(decode<M>(encode(r->message, route_of(r->id))).has_value());
}

template <class M>
void proprietary(const can_frame& f, std::uint16_t manufacturer) {
  const auto r = decode_proprietary<M>(f, manufacturer);
  if (!r) return;
  CGW_FUZZ_CHECK(finite(r->message));
  CGW_FUZZ_CHECK(
      decode_proprietary<M>(encode(r->message, route_of(r->id), manufacturer), manufacturer)
          .has_value());
}

void decode_all(const can_frame& f, std::uint16_t manufacturer, std::uint8_t gateway) {
  proprietary<GatewayCommandMsg>(f, manufacturer);
  proprietary<GatewayCommandAckMsg>(f, manufacturer);
  proprietary<CalibrationStatusMsg>(f, manufacturer);
  proprietary<CompassFieldMsg>(f, manufacturer);
  proprietary<CompassFieldRawMsg>(f, manufacturer);
  for (const bool sigma : {false, true}) {
    const auto r = sigma ? decode_calibration_result_sigma(f, manufacturer)
                         : decode_calibration_result(f, manufacturer);
    if (!r) continue;
    CGW_FUZZ_CHECK(finite(r->message));
    const auto frames = encode(r->message, route_of(r->id), manufacturer);
    CGW_FUZZ_CHECK(decode_calibration_result(frames[0], manufacturer).has_value());
    CGW_FUZZ_CHECK(decode_calibration_result_sigma(frames[1], manufacturer).has_value());
  }

  // The gateway's receive path for commands: ok ones carry a sequence.
  const N2kCommandDecode d = decode_calibration_command(f, gateway, manufacturer);
  if (d.decode.status == CommandFrameStatus::ok) CGW_FUZZ_CHECK(d.decode.command.sequence);
  if (d.decode.malformed()) CGW_FUZZ_CHECK(d.decode.is_command());

  if (const N2kMessageSpec* spec = identify(f, manufacturer, gateway)) {
    CGW_FUZZ_CHECK(is_message(*spec, f, manufacturer));
    const DecodedSignals s = decode_signals(*spec, payload_of_frame(f));
    for (const SignalValue& v : s.view())
      CGW_FUZZ_CHECK(finite_or_absent(v.value()));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // compass-decode keeps its fast-packet state across the lines of one input.
  N2kFrameText text{N2kDecodeOptions{}};
  cgw::fuzz::for_each_frame(data, size, [&](const cgw::fuzz::FrameRecord& r) {
    const can_frame& f = r.frame;
    if (const auto id = parse_can_id(f.can_id)) {
      CGW_FUZZ_CHECK(parse_can_id(to_can_id(*id)) == id);
      CGW_FUZZ_CHECK(to_can_id(*id) == (f.can_id & (CAN_EFF_MASK | CAN_EFF_FLAG)));
    }
    standard<VesselHeading>(f);
    standard<RateOfTurn>(f);
    standard<Attitude>(f);
    standard<MagneticVariation>(f);
    standard<Heartbeat>(f);
    standard<IsoAcknowledgement>(f);
    standard<IsoRequest>(f);
    standard<IsoAddressClaim>(f);
    (void)read_proprietary_header(cgw::fuzz::frame_bytes(f));

    // The default manufacturer and gateway address, and those the frame itself names, so that
    // mutated headers and destinations still reach the proprietary decoders.
    decode_all(f, kDefaultManufacturerCode, kDefaultGatewayAddress);
    if (const auto h = read_proprietary_header(cgw::fuzz::frame_bytes(f))) {
      const auto id = parse_can_id(f.can_id & ~CAN_RTR_FLAG);
      decode_all(f, h->manufacturer_code, id ? id->destination : kDefaultGatewayAddress);
    }
    (void)text.describe_record(CandumpRecord{.interface = "can0", .frame = f, .fd = f.len > 8});
  });
  return 0;
}
