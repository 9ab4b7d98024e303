// Benchmarks of compass-calibrate's phases on a 100k-row swing (docs/PERFORMANCE.md,
// "compass-calibrate"; issue 12: the whole process in 120 ms). The reader alone from memory and
// from a file, then what the process does after it: the default estimate() and the JSON output,
// so that the whole-process figure of tools/bench/compass-calibrate-100k.sh can be split up.
//
// Input: by default a swing generated here with the columns and number format of
// tools/bench/compass-calibrate-gen.py; `--csv=FILE` (after the benchmark flags) reads FILE
// instead, e.g. the very file the whole-process script times.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include "calib/estimate.hpp"
#include "calib/units.hpp"
#include "tools/compass-calibrate/csv_reader.hpp"
#include "tools/compass-calibrate/result_json.hpp"

namespace {

using namespace cgw::calib;
using cli::CsvResult;

std::string g_csv_path;  // --csv=FILE, empty for the generated swing
std::string g_text;      // the CSV text every benchmark reads
std::string g_tmp_path;  // g_text on disk, for the file benchmark

// A full turn like compass-calibrate-gen.py writes (8 columns, 4 decimals); the values need not
// match the script's exactly, the layout and digits are what the reader's speed depends on.
std::string generated_swing(std::size_t n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Matrix3d m = sensor_from_body({deg_to_rad(1.2), deg_to_rad(-2.1)});
  std::string out =
      "# Synthetic swing, compass_calibrate_bench\n"
      "t,mx,my,mz,pitch,roll,ref_heading,temp_c\n";
  out.reserve(n * 70);
  char line[256];
  for (std::size_t i = 0; i < n; ++i) {
    const double psi = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const Eigen::Vector3d b(20.0 * std::cos(psi) + 3.0, -20.0 * std::sin(psi) - 1.5, 45.8);
    const Eigen::Vector3d s = m * b + 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const int len =
        std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.1f\n",
                      0.125 * static_cast<double>(i), s.x(), s.y(), s.z(), -1.2 + 0.1 * g(rng),
                      -2.1 + 0.1 * g(rng), std::fmod(rad_to_deg(psi) + 1.0, 360.0),
                      21.0 + 1e-4 * static_cast<double>(i));
    out.append(line, static_cast<std::size_t>(len));
  }
  return out;
}

std::size_t rows_of(const CsvResult& r) {
  return r.data.samples.size();
}

void BM_CsvReadFromMemory(benchmark::State& state) {
  std::size_t rows = 0;
  for (auto _ : state) {
    const CsvResult r = cli::read_calibration_csv(std::string_view(g_text), false);
    rows = rows_of(r);
    benchmark::DoNotOptimize(r.data.samples.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rows));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(g_text.size()));
  state.counters["rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_CsvReadFromMemory)->Unit(benchmark::kMillisecond);

// As compass-calibrate reads a named file: an ifstream handed to the reader (page cache warm).
void BM_CsvReadFromFile(benchmark::State& state) {
  std::size_t rows = 0;
  for (auto _ : state) {
    std::ifstream f(g_tmp_path);
    const CsvResult r = cli::read_calibration_csv(f, false);
    rows = rows_of(r);
    benchmark::DoNotOptimize(r.data.samples.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rows));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(g_text.size()));
}
BENCHMARK(BM_CsvReadFromFile)->Unit(benchmark::kMillisecond);

// What the tool runs on the parsed samples by default (plane method with the in-plane iron fit).
void BM_EstimateDefault(benchmark::State& state) {
  const CsvResult csv = cli::read_calibration_csv(std::string_view(g_text), false);
  for (auto _ : state)
    benchmark::DoNotOptimize(estimate(csv.data.samples));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(csv.data.samples.size()));
}
BENCHMARK(BM_EstimateDefault)->Unit(benchmark::kMillisecond);

// The same without the iron ellipse (what fit_in_plane_iron = false would save; the tool has no
// flag for it, and its JSON would then have null hard_iron and deviation).
void BM_EstimateNoIron(benchmark::State& state) {
  const CsvResult csv = cli::read_calibration_csv(std::string_view(g_text), false);
  EstimatorOptions o;
  o.fit_in_plane_iron = false;
  for (auto _ : state)
    benchmark::DoNotOptimize(estimate(csv.data.samples, o));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(csv.data.samples.size()));
}
BENCHMARK(BM_EstimateNoIron)->Unit(benchmark::kMillisecond);

void BM_ResultJson(benchmark::State& state) {
  const CsvResult csv = cli::read_calibration_csv(std::string_view(g_text), false);
  const CalibrationResult r = estimate(csv.data.samples);
  for (auto _ : state)
    benchmark::DoNotOptimize(cli::result_to_json(r, 0).dump(2));
}
BENCHMARK(BM_ResultJson)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a.rfind("--csv=", 0) == 0) {
      g_csv_path = std::string(a.substr(6));
    } else {
      std::cerr << "compass_calibrate_bench: unknown argument '" << a << "'\n";
      return 2;
    }
  }
  if (g_csv_path.empty()) {
    g_text = generated_swing(100000);
    g_tmp_path = "/tmp/compass_calibrate_bench." + std::to_string(::getpid()) + ".csv";
    std::ofstream(g_tmp_path) << g_text;
  } else {
    std::ifstream f(g_csv_path);
    if (!f) {
      std::cerr << "compass_calibrate_bench: cannot open '" << g_csv_path
                << "': " << std::strerror(errno) << "\n";
      return 2;
    }
    std::ostringstream ss;
    ss << f.rdbuf();
    g_text = ss.str();
    g_tmp_path = g_csv_path;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (g_csv_path.empty()) std::remove(g_tmp_path.c_str());
  return 0;
}
