#include "can/j1939/standard_pgns.hpp"

#include <cmath>

#include "can/j1939/j1939_catalog.hpp"
#include "can/j1939/j1939_codec.hpp"

namespace cgw::can::j1939 {
namespace {

constexpr auto kVds = J1939MessageKind::vehicle_direction_speed;
constexpr std::size_t kVdsBearing = j1939_signal_index(kVds, "CompassBearing");
constexpr std::size_t kVdsPitch = j1939_signal_index(kVds, "Pitch");

constexpr auto kSsi = J1939MessageKind::slope_sensor_information;
constexpr std::size_t kSsiPitch = j1939_signal_index(kSsi, "PitchAngle");
constexpr std::size_t kSsiRoll = j1939_signal_index(kSsi, "RollAngle");
constexpr std::size_t kSsiPitchRate = j1939_signal_index(kSsi, "PitchRate");
constexpr std::size_t kSsiPitchFom = j1939_signal_index(kSsi, "PitchAngleFigureOfMerit");
constexpr std::size_t kSsiRollFom = j1939_signal_index(kSsi, "RollAngleFigureOfMerit");
constexpr std::size_t kSsiPitchRateFom = j1939_signal_index(kSsi, "PitchRateFigureOfMerit");
constexpr std::size_t kSsiCompensated = j1939_signal_index(kSsi, "PitchAndRollCompensated");
constexpr std::size_t kSsiLatency = j1939_signal_index(kSsi, "RollAndPitchMeasurementLatency");

// The bearing reduced to [0, 360), and to 0 when it would round up to 360.
std::optional<double> reduced_bearing(std::optional<double> deg, double scale) noexcept {
  if (!deg || !std::isfinite(*deg)) return std::nullopt;
  double x = std::fmod(*deg, 360.0);
  if (x < 0.0) x += 360.0;
  if (std::llround(x / scale) >= std::llround(360.0 / scale)) x = 0.0;
  return x;
}

// Raw values by signal index; signals never set stay not-available.
class PayloadBuilder {
 public:
  explicit PayloadBuilder(J1939MessageKind kind) noexcept : spec_(j1939_message_spec(kind)) {
    for (std::size_t i = 0; i < spec_.signals.size(); ++i) {
      raw_[i] = spec_.signals[i].not_available_raw;
    }
  }
  PayloadBuilder& set(std::size_t index, std::optional<double> physical) noexcept {
    raw_[index] = to_raw(spec_.signals[index], physical);
    return *this;
  }
  PayloadBuilder& set_raw(std::size_t index, std::int64_t raw) noexcept {
    raw_[index] = raw;
    return *this;
  }
  Payload build() const noexcept {
    return encode_raw(spec_, std::span<const std::int64_t>(raw_.data(), spec_.signals.size()));
  }

 private:
  const J1939MessageSpec& spec_;
  std::array<std::int64_t, kMaxSignalsPerMessage> raw_{};
};

std::int64_t state_raw(std::optional<bool> b) noexcept {
  if (!b) return 3;
  return *b ? 1 : 0;
}

}  // namespace

std::array<std::uint8_t, 8> encode(const VehicleDirectionSpeed& m) noexcept {
  const double scale = j1939_message_spec(kVds).signals[kVdsBearing].scale;
  return PayloadBuilder(kVds)
      .set(kVdsBearing, reduced_bearing(m.compass_bearing_deg, scale))
      .set(kVdsPitch, m.pitch_deg)
      .build();
}

std::array<std::uint8_t, 8> encode(const SlopeSensorInformation& m) noexcept {
  return PayloadBuilder(kSsi)
      .set(kSsiPitch, m.pitch_deg)
      .set(kSsiRoll, m.roll_deg)
      .set(kSsiPitchRate, m.pitch_rate_deg_s)
      .set_raw(kSsiPitchFom, static_cast<std::uint8_t>(m.pitch_fom) & 0x3u)
      .set_raw(kSsiRollFom, static_cast<std::uint8_t>(m.roll_fom) & 0x3u)
      .set_raw(kSsiPitchRateFom, static_cast<std::uint8_t>(m.pitch_rate_fom) & 0x3u)
      .set_raw(kSsiCompensated, state_raw(m.compensated))
      .set(kSsiLatency, m.latency_ms)
      .build();
}

std::optional<VehicleDirectionSpeed> decode_vehicle_direction_speed(
    std::span<const std::uint8_t> payload) noexcept {
  const J1939MessageSpec& spec = j1939_message_spec(kVds);
  if (!accepts_length(spec, payload.size())) return std::nullopt;
  const DecodedSignals d = decode_signals(spec, payload);
  return VehicleDirectionSpeed{.compass_bearing_deg = d.values[kVdsBearing].value(),
                               .pitch_deg = d.values[kVdsPitch].value()};
}

std::optional<SlopeSensorInformation> decode_slope_sensor_information(
    std::span<const std::uint8_t> payload) noexcept {
  const J1939MessageSpec& spec = j1939_message_spec(kSsi);
  if (!accepts_length(spec, payload.size())) return std::nullopt;
  const DecodedSignals d = decode_signals(spec, payload);
  const auto fom = [&d](std::size_t i) {
    return static_cast<FigureOfMerit>(static_cast<std::uint8_t>(d.values[i].raw));
  };
  const std::int64_t compensated = d.values[kSsiCompensated].raw;
  return SlopeSensorInformation{
      .pitch_deg = d.values[kSsiPitch].value(),
      .roll_deg = d.values[kSsiRoll].value(),
      .pitch_rate_deg_s = d.values[kSsiPitchRate].value(),
      .pitch_fom = fom(kSsiPitchFom),
      .roll_fom = fom(kSsiRollFom),
      .pitch_rate_fom = fom(kSsiPitchRateFom),
      .compensated = compensated <= 1 ? std::optional<bool>(compensated == 1) : std::nullopt,
      .latency_ms = d.values[kSsiLatency].value()};
}

}  // namespace cgw::can::j1939
