// Fuzzes the native protocol's frame decoders (can/messages.hpp decode<M>, decode_gateway_command,
// the generic catalog codec, compass-decode's frame text) with arbitrary IDs, DLCs and data, under
// standard and extended identifiers; a decoded message must re-encode to a frame it decodes from.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "can/id_scheme.hpp"
#include "can/message_catalog.hpp"
#include "can/messages.hpp"
#include "can/signal_codec.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/compass-decode/frame_text.hpp"

namespace {

using namespace cgw::can;
using cgw::fuzz::finite_or_absent;

bool finite(const CompassHeadingMsg& m) {
  return finite_or_absent(m.heading_deg) && finite_or_absent(m.pitch_deg) &&
         finite_or_absent(m.roll_deg);
}
bool finite(const CompassFieldMsg& m) {
  return finite_or_absent(m.x_body_uT) && finite_or_absent(m.y_body_uT) &&
         finite_or_absent(m.z_body_uT);
}
bool finite(const CompassFieldRawMsg& m) {
  return finite_or_absent(m.x_sensor_uT) && finite_or_absent(m.y_sensor_uT) &&
         finite_or_absent(m.z_sensor_uT);
}
bool finite(const CalibrationStatusMsg& m) {
  return finite_or_absent(m.progress_pct) && finite_or_absent(m.coverage_deg);
}
bool finite(const CalibrationResultMsg& m) {
  return finite_or_absent(m.alpha_deg) && finite_or_absent(m.beta_deg) &&
         finite_or_absent(m.sigma_alpha_deg) && finite_or_absent(m.sigma_beta_deg);
}
template <class M>
bool finite(const M&) {
  return true;  // no floating-point fields
}

// decode<M>: when it accepts the frame, the message's values are numbers and its encoding is a
// frame of the same message and node again.
template <class M>
void decode_and_reencode(const can_frame& f, const IdScheme& ids) {
  const std::optional<M> m = decode<M>(f, ids);
  if (!m) return;
  CGW_FUZZ_CHECK(finite(*m));
  CGW_FUZZ_CHECK(decode<M>(encode(*m, ids), ids).has_value());
}

void decode_all(const can_frame& f, const IdScheme& ids) {
  decode_and_reencode<CompassHeadingMsg>(f, ids);
  decode_and_reencode<CompassFieldMsg>(f, ids);
  decode_and_reencode<CompassFieldRawMsg>(f, ids);
  decode_and_reencode<GatewayCommandMsg>(f, ids);
  decode_and_reencode<GatewayCommandAckMsg>(f, ids);
  decode_and_reencode<CalibrationStatusMsg>(f, ids);
  decode_and_reencode<CalibrationResultMsg>(f, ids);
  decode_and_reencode<GatewayHealthMsg>(f, ids);
  decode_and_reencode<GatewayCountersMsg>(f, ids);
  decode_and_reencode<GatewayDropsMsg>(f, ids);

  // The gateway's receive path: a command is ok (with a sequence) or malformed, and only an ok
  // one is a GatewayCommandMsg.
  const CommandDecode d = decode_gateway_command(f, ids);
  const auto command = decode<GatewayCommandMsg>(f, ids);
  CGW_FUZZ_CHECK(command.has_value() == (d.status == CommandFrameStatus::ok));
  if (d.status == CommandFrameStatus::ok) {
    CGW_FUZZ_CHECK(d.command.sequence.has_value());
    CGW_FUZZ_CHECK(*command == d.command);
  }
  if (d.malformed()) CGW_FUZZ_CHECK(d.is_command());

  // The generic codec on whatever catalog message the ID names (compass-decode's path).
  if (const auto id = identify(f.can_id, ids)) {
    const MessageSpec& spec = message_spec(id->kind);
    const DecodedSignals s = decode_signals(spec, f);
    CGW_FUZZ_CHECK(s.count == spec.signals.size());
    for (const SignalValue& v : s.view())
      CGW_FUZZ_CHECK(finite_or_absent(v.value()));
  }
  (void)describe_frame(f, false, DecodeOptions{ids, true});
  (void)describe_frame(f, true, DecodeOptions{ids, false});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cgw::fuzz::for_each_frame(data, size, [](const cgw::fuzz::FrameRecord& r) {
    const can_frame& f = r.frame;
    // The node ids the frame could be addressed to, in either identifier layout (the low bits
    // name the node; in 29-bit commands the destination is the second byte).
    const auto node = static_cast<std::uint8_t>(f.can_id & 0xFu);
    decode_all(f, default_scheme(false, 0));
    decode_all(f, default_scheme(false, node));
    for (const auto n : {f.can_id & 0xFFu, (f.can_id >> 8) & 0xFFu}) {
      if (n <= kMaxExtendedNodeId)
        decode_all(f, default_scheme(true, static_cast<std::uint8_t>(n)));
    }
  });
  return 0;
}
