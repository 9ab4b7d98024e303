// Benchmarks of the calibration math (docs/PERFORMANCE.md, "Calibration math"). Targets from
// issue 3: a 10k-sample plane fit under 1 ms, compensation under 50 ns per sample.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "calib/compensation.hpp"
#include "calib/coverage_tracker.hpp"
#include "calib/estimate.hpp"
#include "calib/paper_method.hpp"
#include "calib/plane_fit.hpp"
#include "calib/units.hpp"

namespace {

using namespace cgw::calib;

// A noisy full swing (conventions.md model): R 20, V 45 (microtesla), hard iron, mounting
// alpha 1.2, beta -2.1 deg, noise 0.05.
std::vector<CalibrationSample> swing(std::size_t n) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 0.05);
  const Eigen::Matrix3d m = sensor_from_body({deg_to_rad(1.2), deg_to_rad(-2.1)});
  std::vector<CalibrationSample> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double psi = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const Eigen::Vector3d b(20.0 * std::cos(psi) + 3.0, -20.0 * std::sin(psi) - 1.5, 45.8);
    out[i].field_sensor = m * b + Eigen::Vector3d(g(rng), g(rng), g(rng));
    out[i].accel_sensor = m * Eigen::Vector3d(0.0, 0.0, -1.0);
    out[i].pitch_sensor_deg = -1.2;
    out[i].roll_sensor_deg = -2.1;
  }
  return out;
}

std::vector<Eigen::Vector3d> fields(const std::vector<CalibrationSample>& s) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(s.size());
  for (const auto& x : s)
    out.push_back(x.field_sensor);
  return out;
}

void BM_PlaneFit(benchmark::State& state) {
  const auto pts = fields(swing(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state)
    benchmark::DoNotOptimize(fit_plane(pts));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_PlaneFit)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// estimate() with the plane method: plane, circle, coverage, verdict (no iron fit).
void BM_EstimatePlaneNoIron(benchmark::State& state) {
  const auto s = swing(static_cast<std::size_t>(state.range(0)));
  EstimatorOptions o;
  o.fit_in_plane_iron = false;
  for (auto _ : state)
    benchmark::DoNotOptimize(estimate(s, o));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EstimatePlaneNoIron)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMicrosecond);

// The whole default estimate(), including the geometric ellipse refinement and deviation.
void BM_EstimateFull(benchmark::State& state) {
  const auto s = swing(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(estimate(s));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EstimateFull)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_PaperFit(benchmark::State& state) {
  const auto pts = fields(swing(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state)
    benchmark::DoNotOptimize(fit_paper(pts, 20, deg_to_rad(1e-6)));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_PaperFit)->Arg(10000)->Unit(benchmark::kMicrosecond);

CommittedCalibration committed(bool iron) {
  CommittedCalibration c;
  c.misalignment = {deg_to_rad(1.2), deg_to_rad(-2.1)};
  if (iron) {
    InPlaneIron i;
    i.hard_iron_body_xy = Eigen::Vector2d(3.0, -1.5);
    i.soft_iron_correction << 0.98, 0.01, 0.01, 1.02;
    c.in_plane_iron = i;
    c.iron_correction_enabled = true;
  }
  return c;
}

enum class TiltKind { none, pitch_roll, accel };

template <TiltKind kTilt, bool kIron, bool kCarrierTilt = true>
void BM_Compensate(benchmark::State& state) {
  const auto s = swing(1024);
  const Compensator comp(committed(kIron));
  std::vector<SensorTilt> tilts(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (kTilt == TiltKind::pitch_roll) {
      tilts[i].pitch_sensor_deg = s[i].pitch_sensor_deg;
      tilts[i].roll_sensor_deg = s[i].roll_sensor_deg;
    } else if (kTilt == TiltKind::accel) {
      tilts[i].accel_sensor = s[i].accel_sensor;
    }
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(comp.compensate(s[i].field_sensor, tilts[i], kCarrierTilt));
    i = (i + 1) & 1023u;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Compensate<TiltKind::none, false>)->Name("BM_Compensate/level");
BENCHMARK(BM_Compensate<TiltKind::none, true>)->Name("BM_Compensate/level_iron");
BENCHMARK(BM_Compensate<TiltKind::pitch_roll, false>)->Name("BM_Compensate/pitch_roll");
BENCHMARK(BM_Compensate<TiltKind::accel, false>)->Name("BM_Compensate/accel");
BENCHMARK(BM_Compensate<TiltKind::accel, true>)->Name("BM_Compensate/accel_iron");
BENCHMARK(BM_Compensate<TiltKind::pitch_roll, false, false>)
    ->Name("BM_Compensate/pitch_roll_heading_only");
BENCHMARK(BM_Compensate<TiltKind::accel, true, false>)
    ->Name("BM_Compensate/accel_iron_heading_only");

void BM_CarrierAttitude(benchmark::State& state) {
  const Compensator comp(committed(false));
  AttitudeDeg a{123.0, 4.0, -7.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(comp.carrier_attitude(a));
    a.heading_deg = a.heading_deg > 359.0 ? 0.0 : a.heading_deg + 0.5;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CarrierAttitude);

// One session: add every sample of a swing, reading the status after each (as the gateway does).
void BM_CoverageTracker(benchmark::State& state) {
  const auto pts = fields(swing(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) {
    CoverageTracker t;
    for (const auto& p : pts) {
      t.add(p);
      benchmark::DoNotOptimize(t.status());
    }
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_CoverageTracker)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
