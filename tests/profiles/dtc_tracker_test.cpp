// DTC bookkeeping of the J1939 profile (gateway/profiles/dtc_tracker.hpp): a condition makes its
// DTC active and counts the occurrence; when it goes away the DTC leaves DM1 and is previously
// active (DM2); a DTC that returns counts again; counts saturate at 126.
#include "gateway/profiles/dtc_tracker.hpp"

#include <set>

#include <gtest/gtest.h>

// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace dtc_tracker_test {
namespace {

using cgw::gateway::profiles::DtcTracker;
using cgw::gateway::profiles::Fault;
using cgw::gateway::profiles::fault_code;
using cgw::gateway::profiles::kFaultCount;

DtcTracker::Conditions only(Fault f) {
  DtcTracker::Conditions c{};
  c[static_cast<std::size_t>(f)] = true;
  return c;
}

TEST(DtcTracker, ActiveThenPreviouslyActiveThenActiveAgain) {
  DtcTracker t;
  EXPECT_FALSE(t.any_active());
  EXPECT_TRUE(t.update(only(Fault::compass_disconnected)));
  EXPECT_TRUE(t.active(Fault::compass_disconnected));
  EXPECT_FALSE(t.previously_active(Fault::compass_disconnected));
  EXPECT_EQ(t.occurrences(Fault::compass_disconnected), 1);
  EXPECT_FALSE(t.update(only(Fault::compass_disconnected)));  // unchanged: no new occurrence
  EXPECT_EQ(t.occurrences(Fault::compass_disconnected), 1);

  EXPECT_TRUE(t.update({}));
  EXPECT_FALSE(t.active(Fault::compass_disconnected));
  EXPECT_TRUE(t.previously_active(Fault::compass_disconnected));
  EXPECT_FALSE(t.any_active());

  EXPECT_TRUE(t.update(only(Fault::compass_disconnected)));
  EXPECT_EQ(t.occurrences(Fault::compass_disconnected), 2);
  EXPECT_FALSE(t.previously_active(Fault::compass_disconnected));  // active again: DM1 only
}

TEST(DtcTracker, OccurrenceCountsSaturateAt126) {
  DtcTracker t;
  for (int i = 0; i < 200; ++i) {
    t.update(only(Fault::can_tx_dropping));
    t.update({});
  }
  EXPECT_EQ(t.occurrences(Fault::can_tx_dropping), 126);
}

TEST(DtcTracker, EveryFaultHasItsOwnProprietaryCode) {
  std::set<std::pair<std::uint32_t, int>> seen;
  for (std::size_t i = 0; i < kFaultCount; ++i) {
    const auto fc = fault_code(static_cast<Fault>(i));
    EXPECT_GE(fc.spn, 520192u);  // J1939's proprietary SPN range
    EXPECT_LE(fc.spn, 524287u);
    EXPECT_LE(fc.fmi, 31);
    EXPECT_FALSE(fc.text.empty());
    EXPECT_TRUE(seen.insert({fc.spn, fc.fmi}).second) << fc.text;
  }
}

}  // namespace

}  // namespace dtc_tracker_test
