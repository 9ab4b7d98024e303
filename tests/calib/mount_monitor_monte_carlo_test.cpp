// Monte Carlo of the mount monitor (issue 15, "What it must show"): compass-sim drives of 30 min
// played in-process (tests/calib/drive_feed.hpp), 8 Hz, field noise 0.3 uT, tilt noise 0.1 deg,
// H = 20 uT, V = 45 uT, hard iron, a calibration swing at the start.
//  - 200 drives without a remount, with and without the device's tilt: ShiftSuspected count;
//  - 200 drives each with a remount of 1.0 and 2.0 deg (random direction) at a random time in
//    5-10 min: detection delay in accumulated turning and minutes, and the estimate against
//    the injected angles in units of its reported sigma.
// Prints the figures docs/calibration.md quotes (run: ctest -R MountMonitorMonteCarlo -V).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "calib/mount_monitor.hpp"
#include "calib/units.hpp"
#include "tests/calib/drive_feed.hpp"

namespace cgw::calib {
namespace {

constexpr int kDrives = 200;
constexpr double kDriveMinutes = 30.0;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

struct DriveResult {
  bool suspected = false;
  double t_suspected_s = 0.0;
  double turning_at_remount_deg = 0.0;
  double turning_at_detection_deg = 0.0;
  std::uint64_t blocks = 0;
  MountMonitorStatus at_end;
};

DriveResult drive(std::uint64_t seed, bool with_tilt, const std::string& script, double remount_s) {
  test::DriveSetup d;
  d.seed = seed;
  sim::SensorModel model = test::make_model(d);
  MountMonitor monitor({}, test::calibrate(model, d.rate_hz));
  DriveResult r;
  bool remount_seen = false;
  test::play(sim::MotionScript::parse(script), model, d.rate_hz,
             [&](double t, const sim::TruthState&, const sim::DeviceReading& reading) {
               if (!remount_seen && t >= remount_s) {
                 remount_seen = true;
                 r.turning_at_remount_deg = monitor.status().counters.turning_deg;
               }
               monitor.add(t, reading.field_sensor_uT,
                           with_tilt ? test::tilt_of(reading) : SensorTilt{});
               if (!r.suspected && monitor.status().state == MountState::shift_suspected) {
                 r.suspected = true;
                 r.t_suspected_s = t;
                 r.turning_at_detection_deg = monitor.status().counters.turning_deg;
               }
             });
  r.blocks = monitor.status().counters.blocks;
  r.at_end = monitor.status();
  return r;
}

// With and without the device's tilt: two cases, not one loop, so that the four cases are of a
// size and run side by side in shards (under ASan and qemu the loop was the run's long pole).
void no_false_alarm_case(bool with_tilt) {
  const MountMonitorSettings settings;
  const double arl_blocks = cusum_false_alarm_arl(settings.cusum, 2);
  int false_alarms = 0;
  std::uint64_t blocks = 0;
  for (int i = 0; i < kDrives; ++i) {
    const auto seed = static_cast<std::uint64_t>(1000 + i);
    const DriveResult r = drive(seed, with_tilt, "drive 30 " + std::to_string(seed), 1e9);
    if (r.suspected) ++false_alarms;
    blocks += r.blocks;
  }
  const double blocks_per_drive = static_cast<double>(blocks) / kDrives;
  std::printf(
      "no remount, %s: %d false ShiftSuspected in %d drives of %.0f min; %.1f blocks "
      "(360 deg of turning) per drive; CUSUM k=%.2f h=%.1f gives %.3g blocks per false "
      "alarm, i.e. an expected %.2e false alarms per drive, %.3f in all %d drives; "
      "observed 0/%d bounds the rate below %.4f per drive (95 %%, rule of three)\n",
      with_tilt ? "with tilt" : "no tilt", false_alarms, kDrives, kDriveMinutes, blocks_per_drive,
      settings.cusum.reference_k, settings.cusum.threshold_h, arl_blocks,
      blocks_per_drive / arl_blocks, blocks_per_drive / arl_blocks * kDrives, kDrives, kDrives,
      3.0 / kDrives);
  EXPECT_EQ(false_alarms, 0) << (with_tilt ? "with tilt" : "no tilt");
  EXPECT_GT(blocks_per_drive, 5.0);  // the drives did exercise the test
}

TEST(MountMonitorMonteCarlo, NoFalseAlarmIn200DrivesWithoutARemountWithTilt) {
  no_false_alarm_case(true);
}

TEST(MountMonitorMonteCarlo, NoFalseAlarmIn200DrivesWithoutARemountNoTilt) {
  no_false_alarm_case(false);
}

void remount_case(double shift_deg) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(shift_deg * 1000.0));
  std::uniform_real_distribution<double> when(300.0, 600.0);
  std::uniform_real_distribution<double> direction(0.0, 2.0 * std::numbers::pi);
  const test::DriveSetup base;
  std::vector<double> delay_deg, delay_min, norm_err;
  int detected = 0, within2 = 0, within3 = 0, early = 0;
  for (int i = 0; i < kDrives; ++i) {
    const auto seed = static_cast<std::uint64_t>(5000 + i);
    const double t_remount = std::round(when(rng));
    const double phi = direction(rng);
    const double alpha = base.alpha_deg + shift_deg * std::cos(phi);
    const double beta = base.beta_deg + shift_deg * std::sin(phi);
    char script[160];
    std::snprintf(script, sizeof script, "drive %.6f %llu; remount %.6f %.6f; drive %.6f %llu",
                  t_remount / 60.0, static_cast<unsigned long long>(seed), alpha, beta,
                  kDriveMinutes - t_remount / 60.0, static_cast<unsigned long long>(seed + 7));
    const DriveResult r = drive(seed, true, script, t_remount);
    if (!r.suspected) continue;
    if (r.t_suspected_s < t_remount) {
      ++early;
      continue;
    }
    ++detected;
    delay_deg.push_back(r.turning_at_detection_deg - r.turning_at_remount_deg);
    delay_min.push_back((r.t_suspected_s - t_remount) / 60.0);
    if (r.at_end.state == MountState::shift_suspected && r.at_end.magnetic) {
      const MountEstimate& m = *r.at_end.magnetic;
      const double ea = (m.misalignment.alpha_rad - deg_to_rad(alpha)) / m.sigma_alpha_rad;
      const double eb = (m.misalignment.beta_rad - deg_to_rad(beta)) / m.sigma_beta_rad;
      for (double e : {ea, eb}) {
        norm_err.push_back(e);
        if (std::abs(e) <= 2.0) ++within2;
        if (std::abs(e) <= 3.0) ++within3;
      }
    }
  }
  double rms = 0.0;
  for (double e : norm_err)
    rms += e * e;
  rms = norm_err.empty() ? std::nan("") : std::sqrt(rms / static_cast<double>(norm_err.size()));
  std::printf(
      "remount %.1f deg at 5-10 min: detected in %d/%d drives within the 30 min "
      "(%d alarms before the remount); delay in turning: median %.0f, 90 %% %.0f, max "
      "%.0f deg; in time: median %.1f, 90 %% %.1f, max %.1f min; estimate at the end vs "
      "injected, in its sigma: RMS %.2f, %d/%zu within 2 sigma, %d/%zu within 3 sigma\n",
      shift_deg, detected, kDrives, early, quantile(delay_deg, 0.5), quantile(delay_deg, 0.9),
      quantile(delay_deg, 1.0), quantile(delay_min, 0.5), quantile(delay_min, 0.9),
      quantile(delay_min, 1.0), rms, within2, norm_err.size(), within3, norm_err.size());
  EXPECT_EQ(early, 0);
  EXPECT_GE(detected, shift_deg >= 2.0 ? kDrives * 99 / 100 : kDrives * 9 / 10);
  // The reported sigma is honest: errors in its units have an RMS near 1 (not 3).
  EXPECT_LT(rms, 1.6);
  EXPECT_GE(within3, static_cast<int>(norm_err.size()) * 95 / 100);
}

TEST(MountMonitorMonteCarlo, RemountOfOneDegree) {
  remount_case(1.0);
}

TEST(MountMonitorMonteCarlo, RemountOfTwoDegrees) {
  remount_case(2.0);
}

}  // namespace
}  // namespace cgw::calib
