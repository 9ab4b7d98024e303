// The live coverage tracker of the calibration session.
#include "calib/coverage_tracker.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "calib/estimate.hpp"
#include "calib/units.hpp"
#include "tests/calib/swing_simulator.hpp"

namespace cgw::calib {
namespace {

CoverageStatus feed(CoverageTracker& t, const std::vector<CalibrationSample>& s, std::size_t from,
                    std::size_t to) {
  for (std::size_t i = from; i < to && i < s.size(); ++i)
    t.add(s[i].field_sensor);
  return t.status();
}

TEST(CoverageTracker, EmptyTrackerReportsNothingCovered) {
  const CoverageTracker t;
  const CoverageStatus s = t.status();
  EXPECT_EQ(s.samples, 0u);
  EXPECT_EQ(s.coverage_deg, 0.0);
  EXPECT_EQ(s.largest_gap_deg, 360.0);
  EXPECT_FALSE(s.plane_known);
}

TEST(CoverageTracker, GrowsWithTheSwingAndReaches360) {
  test::SwingSpec spec;
  spec.mounting = {deg_to_rad(3.0), deg_to_rad(-4.0)};
  spec.noise = 0.5;
  spec.samples = 720;
  spec.hard_iron_body = Eigen::Vector3d(60.0, -30.0, 5.0);
  const auto samples = test::simulate_swing(spec);
  CoverageTracker t;
  const CoverageStatus quarter = feed(t, samples, 0, 180);
  EXPECT_TRUE(quarter.plane_known);
  EXPECT_NEAR(quarter.coverage_deg, 90.0, 3.0);
  const CoverageStatus half = feed(t, samples, 180, 360);
  EXPECT_NEAR(half.coverage_deg, 180.0, 3.0);
  EXPECT_NEAR(half.largest_gap_deg, 180.0, 3.0);
  const CoverageStatus done = feed(t, samples, 360, 720);
  EXPECT_EQ(done.samples, 720u);
  EXPECT_EQ(done.coverage_deg, 360.0);
  EXPECT_LE(done.largest_gap_deg, 2.0);
}

TEST(CoverageTracker, MeasuresAboutTheCircleCentreNotTheOrigin) {
  // Hard iron larger than the in-plane field: about the origin a 120-degree arc would look like
  // a few tens of degrees. Once the plane is known the tracker measures about the fitted centre.
  test::SwingSpec spec;
  spec.radius = 100.0;
  spec.hard_iron_body = Eigen::Vector3d(250.0, 80.0, 0.0);
  spec.span_deg = 120.0;
  spec.samples = 300;
  spec.noise = 0.2;
  const auto samples = test::simulate_swing(spec);
  CoverageTracker t;
  const CoverageStatus s = feed(t, samples, 0, samples.size());
  EXPECT_TRUE(s.plane_known);
  EXPECT_NEAR(s.coverage_deg, 120.0, 2.0);
  // And agrees with the offline estimator on the same data.
  EXPECT_NEAR(s.coverage_deg, estimate(samples).coverage_deg, 2.0);
}

TEST(CoverageTracker, ProvisionalAzimuthBeforeThePlaneIsKnown) {
  test::SwingSpec spec;
  spec.samples = 360;
  spec.noise = 0.0;
  const auto samples = test::simulate_swing(spec);
  CoverageTracker t;
  const CoverageStatus s = feed(t, samples, 0, 6);  // fewer than min_samples_for_plane
  EXPECT_FALSE(s.plane_known);
  EXPECT_NEAR(s.coverage_deg, 5.0, 1.0);  // six samples one degree apart
  EXPECT_EQ(s.samples, 6u);
}

TEST(CoverageTracker, IgnoresNonFiniteSamplesAndResets) {
  CoverageTracker t;
  t.add(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  EXPECT_EQ(t.status().samples, 0u);
  t.add(Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(t.status().samples, 1u);
  t.reset();
  EXPECT_EQ(t.status().samples, 0u);
  EXPECT_EQ(t.status().coverage_deg, 0.0);
}

TEST(CoverageTracker, NoisyShortArcIsNotOverstated) {
  // A noisy 30-degree arc: the plane may not be determined yet; whatever the tracker reports,
  // it must not claim much more than was swept.
  test::SwingSpec spec;
  spec.span_deg = 30.0;
  spec.samples = 60;
  spec.noise = 2.0;
  const auto samples = test::simulate_swing(spec);
  CoverageTracker t;
  const CoverageStatus s = feed(t, samples, 0, samples.size());
  EXPECT_LT(s.coverage_deg, 45.0);
  EXPECT_GT(s.coverage_deg, 20.0);
}

}  // namespace
}  // namespace cgw::calib
