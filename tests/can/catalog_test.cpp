// The message catalog against the protocol's requirements (issue 5): exact message and signal
// names, VAL_ names, resolutions, cycle times, and the layout rules every signal must obey.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "can/message_catalog.hpp"
#include "can/signal_codec.hpp"

namespace {

using namespace cgw::can;

const MessageSpec* find_message(std::string_view name) {
  for (const MessageSpec& m : kMessageCatalog) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const SignalSpec* find_signal(const MessageSpec& m, std::string_view name) {
  for (const SignalSpec& s : m.signals) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::set<std::string> value_names(const SignalSpec& s) {
  std::set<std::string> names;
  for (std::int64_t raw = 0; raw < (std::int64_t{1} << s.length); ++raw) {
    if (s.value_name != nullptr && !s.value_name(raw).empty()) {
      names.insert(std::string(s.value_name(raw)));
    }
  }
  return names;
}

struct Required {
  std::string message;
  std::vector<std::string> signals;
};

TEST(MessageCatalog, HasExactlyTheRequiredMessageAndSignalNames) {
  const std::vector<Required> required = {
      {"CompassHeading",
       {"Heading", "Pitch", "Roll", "HeadingReference", "Compensated", "LevelAssumed",
        "SensorState", "Counter"}},
      {"CompassField", {"FieldX", "FieldY", "FieldZ"}},
      {"CompassFieldRaw", {"RawFieldX", "RawFieldY", "RawFieldZ"}},
      {"CalibrationStatus", {"State", "Progress", "CoverageDeg", "Samples", "Reason"}},
      {"CalibrationResult", {"Alpha", "Beta", "SigmaAlpha", "SigmaBeta", "Quality", "Active"}},
      {"GatewayCommand", {"Opcode", "Sequence", "Argument"}},
      {"GatewayCommandAck", {"Opcode", "Sequence", "Result"}},
      {"GatewayHealth",
       {"Uptime", "SensorState", "BusState", "CalibrationFile", "SerialLinesAccepted",
        "SerialLinesRejected", "CanFramesDropped", "CommandsRejected"}},
      {"GatewayCounters", {"SerialLinesAccepted", "SerialLinesRejected"}},
      {"GatewayDrops",
       {"CanRxDroppedKernel", "CommandsDroppedBudget", "CanFramesDropped", "CommandsRejected"}},
      {"CompassIntegrity",
       {"Page", "MountState", "MountAlpha", "MountBeta", "MountSigmaAlpha", "MountSigmaBeta",
        "WindowTurning", "TiltAlpha", "TiltBeta", "TiltSigmaAlpha", "TiltSigmaBeta",
        "EstimatesDisagree", "Disturbed", "MagnitudeDeviation", "InclinationDeviation",
        "HeadingSigma", "Disturbances"}},
  };
  ASSERT_EQ(required.size(), kMessageCatalog.size());
  for (const Required& r : required) {
    const MessageSpec* m = find_message(r.message);
    ASSERT_NE(m, nullptr) << r.message;
    for (const std::string& s : r.signals) {
      EXPECT_NE(find_signal(*m, s), nullptr) << r.message << "." << s;
    }
  }
}

TEST(MessageCatalog, IsIndexedByKindAndNamesAreUnique) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < kMessageCatalog.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(kMessageCatalog[i].kind), i);
    EXPECT_TRUE(names.insert(kMessageCatalog[i].name).second) << kMessageCatalog[i].name;
    std::set<std::string_view> signal_names;
    for (const SignalSpec& s : kMessageCatalog[i].signals) {
      EXPECT_TRUE(signal_names.insert(s.name).second) << s.name;
    }
    EXPECT_LE(kMessageCatalog[i].signals.size(), kMaxSignalsPerMessage);
  }
}

// Within one frame: the signals of every page (and the multiplexor) plus those of one page.
TEST(MessageCatalog, SignalsFitTheFrameWithoutOverlapping) {
  for (const MessageSpec& m : kMessageCatalog) {
    EXPECT_EQ(m.dlc, 8) << m.name;
    std::set<std::int64_t> pages{-1};
    for (const SignalSpec& s : m.signals)
      pages.insert(s.page);
    for (const std::int64_t page : pages) {
      std::uint64_t used = 0;
      for (const SignalSpec& s : m.signals) {
        if (s.page >= 0 && s.page != page) continue;
        ASSERT_GE(s.length, 1) << m.name << "." << s.name;
        ASSERT_LE(s.length, 32) << m.name << "." << s.name;
        ASSERT_LE(s.start_bit + s.length, m.dlc * 8) << m.name << "." << s.name;
        const std::uint64_t bits = ((std::uint64_t{1} << s.length) - 1) << s.start_bit;
        EXPECT_EQ(used & bits, 0u) << m.name << "." << s.name << " overlaps another signal";
        used |= bits;
      }
    }
  }
}

// A multiplexed message has one multiplexor, signals of every page outside any page, and each
// page value a named value of the multiplexor (its VAL_ table says which page is which).
TEST(MessageCatalog, MultiplexedMessagesAreWellFormed) {
  std::size_t multiplexed = 0;
  for (const MessageSpec& m : kMessageCatalog) {
    std::size_t muxes = 0;
    for (const SignalSpec& s : m.signals) {
      if (s.multiplexor) {
        ++muxes;
        EXPECT_EQ(s.start_bit, 0) << m.name << "." << s.name << " (kMultiplexorBits)";
        EXPECT_EQ(s.length, kMultiplexorBits) << m.name << "." << s.name;
        EXPECT_LT(s.page, 0) << m.name << "." << s.name;
        EXPECT_NE(s.value_name, nullptr) << m.name << "." << s.name;
      }
    }
    EXPECT_LE(muxes, 1u) << m.name;
    const std::size_t mux = multiplexor_index(m);
    for (const SignalSpec& s : m.signals) {
      if (s.page < 0) continue;
      ASSERT_LT(mux, m.signals.size()) << m.name << "." << s.name << ": a page without multiplexor";
      EXPECT_FALSE(m.signals[mux].value_name(s.page).empty()) << m.name << "." << s.name;
    }
    if (muxes == 1) ++multiplexed;
  }
  EXPECT_EQ(multiplexed, 1u) << "CompassIntegrity";
  EXPECT_LT(multiplexor_index(message_spec(MessageKind::compass_integrity)),
            message_spec(MessageKind::compass_integrity).signals.size());
}

TEST(MessageCatalog, EverySignalHasANotAvailableValueOutsideItsValidRange) {
  for (const MessageSpec& m : kMessageCatalog) {
    for (const SignalSpec& s : m.signals) {
      SCOPED_TRACE(std::string(m.name) + "." + std::string(s.name));
      const RawRange r = valid_raw_range(s);
      const std::int64_t lo = s.is_signed ? -(std::int64_t{1} << (s.length - 1)) : 0;
      const std::int64_t hi =
          s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1 : (std::int64_t{1} << s.length) - 1;
      EXPECT_FALSE(s.comment.empty());
      EXPECT_EQ(s.comment.find('"'), std::string_view::npos) << "quotes break CM_";
      if (!s.has_not_available) {
        // The cumulative counters: every raw value is a count, and the count wraps.
        EXPECT_TRUE(m.kind == MessageKind::gateway_counters ||
                    m.kind == MessageKind::gateway_drops);
        EXPECT_FALSE(s.is_signed);
        EXPECT_EQ(r.min, lo);
        EXPECT_EQ(r.max, hi);
        EXPECT_EQ(s.out_of_range, OutOfRange::wrap);
        continue;
      }
      EXPECT_GE(r.min, lo);
      EXPECT_LE(r.max, hi);
      EXPECT_LE(r.min, r.max);
      EXPECT_TRUE(s.not_available_raw < r.min || s.not_available_raw > r.max);
      EXPECT_GE(s.not_available_raw, lo);
      EXPECT_LE(s.not_available_raw, hi);
      // J1939 convention: all ones, or the largest positive value of a signed signal.
      EXPECT_EQ(s.not_available_raw, hi);
      // The physical limits are whole raw steps (the DBC's [min|max] decode exactly).
      EXPECT_NEAR(s.offset + static_cast<double>(r.min) * s.scale, s.minimum, s.scale * 1e-6);
      EXPECT_NEAR(s.offset + static_cast<double>(r.max) * s.scale, s.maximum, s.scale * 1e-6);
    }
    EXPECT_FALSE(m.comment.empty()) << m.name;
  }
}

TEST(MessageCatalog, ValueTablesCarryTheRequiredNames) {
  const auto names = [](std::string_view msg, std::string_view sig) {
    const MessageSpec* m = find_message(msg);
    const SignalSpec* s = m ? find_signal(*m, sig) : nullptr;
    return s ? value_names(*s) : std::set<std::string>{};
  };
  const auto includes = [](const std::set<std::string>& have, std::set<std::string> want) {
    return std::includes(have.begin(), have.end(), want.begin(), want.end());
  };
  EXPECT_EQ(names("CompassHeading", "HeadingReference"),
            (std::set<std::string>{"Magnetic", "True"}));
  const MessageSpec& heading = message_spec(MessageKind::compass_heading);
  EXPECT_EQ(find_signal(heading, "HeadingReference")->value_name(0), "Magnetic");
  EXPECT_EQ(find_signal(heading, "HeadingReference")->value_name(1), "True");
  EXPECT_TRUE(includes(names("CompassHeading", "SensorState"), {"Ok", "NoData", "Disconnected"}));
  EXPECT_TRUE(includes(names("CalibrationStatus", "State"),
                       {"Idle", "Collecting", "Computing", "Ready", "Failed", "Committed"}));
  EXPECT_TRUE(includes(names("CalibrationResult", "Quality"), {"Good", "Poor", "Rejected"}));
  EXPECT_TRUE(
      includes(names("GatewayCommand", "Opcode"),
               {"StartCalibration", "FinishCalibration", "AbortCalibration", "CommitCalibration",
                "RevertCalibration", "RequestStatus", "SetDeclination"}));
  EXPECT_EQ(names("GatewayCommand", "Opcode"), names("GatewayCommandAck", "Opcode"));
  EXPECT_TRUE(includes(
      names("GatewayCommandAck", "Result"),
      {"Ok", "RejectedInState", "BadArgument", "UnknownOpcode", "NotAuthorized", "Malformed"}));
  EXPECT_TRUE(
      includes(names("GatewayHealth", "BusState"), {"Active", "Passive", "BusOff", "Down"}));
  EXPECT_EQ(names("CompassHeading", "Compensated"), (std::set<std::string>{"No", "Yes"}));
  EXPECT_EQ(names("CompassHeading", "LevelAssumed"), (std::set<std::string>{"No", "Yes"}));
  EXPECT_EQ(names("GatewayHealth", "CalibrationFile"),
            (std::set<std::string>{"Ok", "Missing", "OtherSensor", "Corrupt"}));
}

TEST(MessageCatalog, ValueTablesComeFromTheWireEnums) {
  // Every enumerator of every wire enum has a name, and the table lists exactly those.
  const MessageSpec& ack = message_spec(MessageKind::gateway_command_ack);
  const SignalSpec& result = *find_signal(ack, "Result");
  for (int raw = 0; raw <= 5; ++raw) {
    EXPECT_EQ(result.value_name(raw), wire_name(static_cast<CommandResult>(raw)));
    EXPECT_FALSE(result.value_name(raw).empty()) << raw;
  }
  EXPECT_TRUE(result.value_name(6).empty());
  EXPECT_EQ(find_signal(message_spec(MessageKind::calibration_status), "Reason")->value_name(7),
            "SensorLost");
}

TEST(MessageCatalog, ResolutionsAndUnitsMeetTheRequirements) {
  const auto sig = [](std::string_view msg, std::string_view name) -> const SignalSpec& {
    return *find_signal(*find_message(msg), name);
  };
  EXPECT_LE(sig("CompassHeading", "Heading").scale, 0.01);
  EXPECT_EQ(sig("CompassHeading", "Heading").unit, "deg");
  EXPECT_LE(sig("CompassHeading", "Pitch").scale, 0.01);
  EXPECT_LE(sig("CompassHeading", "Roll").scale, 0.01);
  for (const char* f : {"FieldX", "FieldY", "FieldZ"}) {
    EXPECT_LE(sig("CompassField", f).scale, 0.01);
    EXPECT_EQ(sig("CompassField", f).unit, "uT");
  }
  for (const char* f : {"RawFieldX", "RawFieldY", "RawFieldZ"}) {
    EXPECT_LE(sig("CompassFieldRaw", f).scale, 0.01);
    EXPECT_EQ(sig("CompassFieldRaw", f).unit, "uT");
  }
  EXPECT_LE(sig("CalibrationResult", "Alpha").scale, 0.001);
  EXPECT_LE(sig("CalibrationResult", "Beta").scale, 0.001);
  EXPECT_EQ(sig("CalibrationResult", "SigmaAlpha").unit, "deg");
  EXPECT_EQ(sig("CalibrationStatus", "Progress").unit, "%");
  EXPECT_EQ(sig("GatewayCommand", "Sequence").length, 8);
  const SignalSpec& arg = sig("GatewayCommand", "Argument");
  EXPECT_EQ(arg.length, 32);
  EXPECT_TRUE(arg.is_signed);
}

TEST(MessageCatalog, CycleTimesMatchTheProtocol) {
  EXPECT_EQ(message_spec(MessageKind::compass_heading).cycle_time_ms, 100u);
  EXPECT_EQ(message_spec(MessageKind::compass_field).cycle_time_ms, 100u);
  EXPECT_EQ(message_spec(MessageKind::compass_field_raw).cycle_time_ms, 100u);
  EXPECT_EQ(message_spec(MessageKind::calibration_status).cycle_time_ms, 5000u);
  EXPECT_EQ(message_spec(MessageKind::calibration_status).fast_cycle_time_ms, 500u);
  EXPECT_EQ(message_spec(MessageKind::gateway_health).cycle_time_ms, 1000u);
  EXPECT_EQ(message_spec(MessageKind::gateway_counters).cycle_time_ms, 1000u);
  EXPECT_EQ(message_spec(MessageKind::gateway_drops).cycle_time_ms, 1000u);
  EXPECT_EQ(message_spec(MessageKind::gateway_command).cycle_time_ms, 0u);
  EXPECT_EQ(message_spec(MessageKind::gateway_command).sender, Sender::service_tool);
  EXPECT_EQ(message_spec(MessageKind::gateway_command_ack).sender, Sender::gateway);
}

// Issue 12 "Counters that count": GatewayHealth's per-period counts saturate at 254, so 20,000
// lines/s read as 254. The cumulative ones are full-width and wrap, and have no not-available
// value to skip.
TEST(MessageCatalog, CountersThatCountAreCumulativeAndWrap) {
  const MessageSpec& c = message_spec(MessageKind::gateway_counters);
  ASSERT_EQ(c.signals.size(), 2u);
  EXPECT_EQ(c.signals[0].name, "SerialLinesAccepted");
  EXPECT_EQ(c.signals[0].start_bit, 0);
  EXPECT_EQ(c.signals[0].length, 32);
  EXPECT_EQ(c.signals[1].name, "SerialLinesRejected");
  EXPECT_EQ(c.signals[1].start_bit, 32);
  EXPECT_EQ(c.signals[1].length, 32);
  const MessageSpec& d = message_spec(MessageKind::gateway_drops);
  const char* drops[] = {"CanRxDroppedKernel", "CommandsDroppedBudget", "CanFramesDropped",
                         "CommandsRejected"};
  ASSERT_EQ(d.signals.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(d.signals[i].name, drops[i]);
    EXPECT_EQ(static_cast<std::size_t>(d.signals[i].start_bit), 16 * i);
    EXPECT_EQ(d.signals[i].length, 16);
  }
  for (const MessageSpec* m : {&c, &d}) {
    for (const SignalSpec& s : m->signals) {
      SCOPED_TRACE(std::string(m->name) + "." + std::string(s.name));
      EXPECT_FALSE(s.has_not_available);
      const std::int64_t top = (std::int64_t{1} << s.length) - 1;
      EXPECT_EQ(interpret(s, top).status, SignalStatus::valid) << "the top value is a count";
      EXPECT_EQ(to_raw(s, static_cast<double>(top) + 1.0), 0) << "and the next one wraps to 0";
      EXPECT_EQ(to_raw(s, static_cast<double>(top)), top);
    }
  }
  // Every other signal keeps its not-available value.
  for (const MessageSpec& m : kMessageCatalog) {
    if (&m == &c || &m == &d) continue;
    for (const SignalSpec& s : m.signals)
      EXPECT_TRUE(s.has_not_available) << m.name << "." << s.name;
  }
}

}  // namespace
