// The J1939 catalog: indexed by kind, SPNs parallel to the signals, standard parameters within
// J1939-71's valid raw ranges, the native messages on the native signal tables (the same
// arrays, not copies), signals inside 8 bytes without overlaps.
#include <cstdint>
#include <set>

#include <gtest/gtest.h>

#include "can/j1939/j1939_catalog.hpp"
#include "can/j1939/j1939_codec.hpp"
#include "can/signal_codec.hpp"

namespace {

using namespace cgw::can;
using namespace cgw::can::j1939;

TEST(J1939Catalog, IsIndexedByKind) {
  for (std::size_t i = 0; i < kJ1939Catalog.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(kJ1939Catalog[i].kind), i) << kJ1939Catalog[i].name;
  }
}

TEST(J1939Catalog, PgnsPrioritiesAndDirections) {
  const auto& vds = j1939_message_spec(J1939MessageKind::vehicle_direction_speed);
  EXPECT_EQ(vds.pgn, 65256u);
  EXPECT_EQ(vds.pgn, 0xFEE8u);
  EXPECT_EQ(vds.priority, 6);
  EXPECT_EQ(vds.cycle_time_ms, 100u);
  const auto& ssi = j1939_message_spec(J1939MessageKind::slope_sensor_information);
  EXPECT_EQ(ssi.pgn, 61459u);
  EXPECT_EQ(ssi.pgn, 0xF013u);
  EXPECT_EQ(ssi.priority, 3);
  EXPECT_EQ(ssi.cycle_time_ms, 100u);

  const struct {
    J1939MessageKind kind;
    std::uint32_t pgn;
    std::uint8_t priority;
    J1939Direction direction;
  } expected[] = {
      {J1939MessageKind::compass_heading, 0xFF40, 3, J1939Direction::broadcast},
      {J1939MessageKind::compass_field, 0xFF41, 6, J1939Direction::broadcast},
      {J1939MessageKind::compass_field_raw, 0xFF42, 6, J1939Direction::broadcast},
      {J1939MessageKind::calibration_status, 0xFF45, 6, J1939Direction::broadcast},
      {J1939MessageKind::calibration_result, 0xFF46, 6, J1939Direction::broadcast},
      {J1939MessageKind::gateway_health, 0xFF47, 6, J1939Direction::broadcast},
      {J1939MessageKind::gateway_counters, 0xFF48, 6, J1939Direction::broadcast},
      {J1939MessageKind::gateway_drops, 0xFF49, 6, J1939Direction::broadcast},
      {J1939MessageKind::gateway_command, 0xEF00, 6, J1939Direction::to_gateway},
      {J1939MessageKind::gateway_command_ack, 0xEF00, 6, J1939Direction::to_tool},
  };
  for (const auto& e : expected) {
    const J1939MessageSpec& m = j1939_message_spec(e.kind);
    EXPECT_EQ(m.pgn, e.pgn) << m.name;
    EXPECT_EQ(m.priority, e.priority) << m.name;
    EXPECT_EQ(m.direction, e.direction) << m.name;
    // Proprietary B broadcast, Proprietary A addressed.
    EXPECT_EQ(is_pdu1_pgn(m.pgn), e.direction != J1939Direction::broadcast) << m.name;
  }
  EXPECT_EQ(sender_of(J1939Direction::to_gateway), Sender::service_tool);
  EXPECT_EQ(sender_of(J1939Direction::to_tool), Sender::gateway);
  EXPECT_EQ(sender_of(J1939Direction::broadcast), Sender::gateway);
}

TEST(J1939Catalog, SpnsAreParallelToTheSignals) {
  for (const J1939MessageSpec& m : kJ1939Catalog) {
    EXPECT_EQ(m.spns.size(), m.signals.size()) << m.name;
  }
  const auto& vds = j1939_message_spec(J1939MessageKind::vehicle_direction_speed);
  EXPECT_EQ(spn_of(vds, j1939_signal_index(vds.kind, "CompassBearing")), 165u);
  EXPECT_EQ(spn_of(vds, j1939_signal_index(vds.kind, "NavigationBasedVehicleSpeed")), 517u);
  EXPECT_EQ(spn_of(vds, j1939_signal_index(vds.kind, "Pitch")), 583u);
  EXPECT_EQ(spn_of(vds, j1939_signal_index(vds.kind, "Altitude")), 580u);
  const auto& ssi = j1939_message_spec(J1939MessageKind::slope_sensor_information);
  const std::pair<std::string_view, std::uint32_t> ssi_spns[] = {
      {"PitchAngle", 3318},
      {"RollAngle", 3319},
      {"PitchRate", 3322},
      {"PitchAngleFigureOfMerit", 3323},
      {"RollAngleFigureOfMerit", 3324},
      {"PitchRateFigureOfMerit", 3325},
      {"PitchAndRollCompensated", 3326},
      {"RollAndPitchMeasurementLatency", 3327}};
  ASSERT_EQ(ssi.signals.size(), std::size(ssi_spns));
  for (std::size_t i = 0; i < ssi.signals.size(); ++i) {
    EXPECT_EQ(ssi.signals[i].name, ssi_spns[i].first);
    EXPECT_EQ(spn_of(ssi, i), ssi_spns[i].second);
  }
  EXPECT_EQ(spn_of(ssi, 99), 0u);
}

TEST(J1939Catalog, StandardParametersSpanJ1939sValidRawRange) {
  for (const auto kind :
       {J1939MessageKind::vehicle_direction_speed, J1939MessageKind::slope_sensor_information}) {
    const J1939MessageSpec& m = j1939_message_spec(kind);
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      const SignalSpec& s = m.signals[i];
      EXPECT_NE(spn_of(m, i), 0u) << s.name;
      EXPECT_FALSE(s.is_signed) << s.name;  // J1939 parameters are offset, never signed
      const RawRange r = valid_raw_range(s);
      EXPECT_EQ(s.not_available_raw, static_cast<std::int64_t>((std::uint64_t{1} << s.length) - 1))
          << s.name;
      if (s.value_name != nullptr) continue;  // 2-bit states: 0, 1 (and 2 error) named
      EXPECT_EQ(r.min, 0) << s.name;
      EXPECT_EQ(r.max, s.length == 16 ? 0xFAFF : 0xFA) << s.name;
      EXPECT_EQ(parameter_range(s.length, static_cast<std::uint64_t>(r.max)),
                ParameterRange::valid);
      EXPECT_EQ(parameter_range(s.length, static_cast<std::uint64_t>(r.max + 1)),
                ParameterRange::reserved);
    }
  }
  const auto& vds = j1939_message_spec(J1939MessageKind::vehicle_direction_speed);
  EXPECT_DOUBLE_EQ(vds.signals[0].scale, 1.0 / 128);
  EXPECT_DOUBLE_EQ(vds.signals[1].scale, 1.0 / 256);
  EXPECT_DOUBLE_EQ(vds.signals[2].offset, -200.0);
  EXPECT_DOUBLE_EQ(vds.signals[3].scale, 0.125);
  EXPECT_DOUBLE_EQ(vds.signals[3].offset, -2500.0);
}

TEST(J1939Catalog, NativeMessagesReuseTheNativeSignalTables) {
  std::set<MessageKind> seen;
  for (const J1939MessageSpec& m : kJ1939Catalog) {
    if (!m.native) continue;
    seen.insert(*m.native);
    const MessageSpec& native = message_spec(*m.native);
    EXPECT_EQ(m.name, native.name);
    EXPECT_EQ(m.signals.data(), native.signals.data()) << m.name << ": not the native array";
    EXPECT_EQ(m.signals.size(), native.signals.size());
    EXPECT_EQ(m.cycle_time_ms, native.cycle_time_ms) << m.name;
    EXPECT_EQ(m.fast_cycle_time_ms, native.fast_cycle_time_ms) << m.name;
    EXPECT_EQ(sender_of(m.direction), native.sender) << m.name;
    for (std::size_t i = 0; i < m.signals.size(); ++i)
      EXPECT_EQ(spn_of(m, i), 0u);
    EXPECT_EQ(&spec_for_native(*m.native), &m);
  }
  EXPECT_EQ(seen.size(), kMessageKindCount) << "every native message is on J1939";
}

// Per frame: the signals of every page plus those of one page (CompassIntegrity is multiplexed).
TEST(J1939Catalog, SignalsFitEightBytesWithoutOverlap) {
  for (const J1939MessageSpec& m : kJ1939Catalog) {
    for (std::int16_t page = -1; page < 16; ++page) {
      std::uint64_t used = 0;
      for (const SignalSpec& s : m.signals) {
        if (s.page >= 0 && s.page != page) continue;
        ASSERT_LE(s.start_bit + s.length, 64) << m.name << "." << s.name;
        const std::uint64_t mask =
            (s.length == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << s.length) - 1)
            << s.start_bit;
        EXPECT_EQ(used & mask, 0u) << m.name << "." << s.name << " overlaps";
        used |= mask;
      }
    }
  }
}

}  // namespace
