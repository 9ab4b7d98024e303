// compass-calibrate: offline misalignment calibration of a compass swing recorded as CSV.
// Usage and formats: docs/calibration.md. Exit status 0 (good/poor), 3 (rejected, JSON still
// printed), 2 (bad input or usage).
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <malloc.h>
#include <string>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <sys/mman.h>

#include "calib/estimate.hpp"
#include "calib/units.hpp"
#include "can/id_scheme.hpp"
#include "can/j1939/j1939_id.hpp"
#include "can/nmea2000/n2k_catalog.hpp"
#include "tools/calibration-plot/svg_plot.hpp"
#include "tools/compass-calibrate/candump_reader.hpp"
#include "tools/compass-calibrate/csv_reader.hpp"
#include "tools/compass-calibrate/result_json.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitRejected = 3;

// The first line that is neither blank nor a '#' comment (candump -L or a CSV header).
std::string first_text_line(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    }
    return line;
  }
  return {};
}

// Issue 12 (100k rows in 120 ms): the run touches some 30 MB once (the samples, the estimator's
// copies of them) and exits, and the first touch of each fresh 4 KiB page was a page fault:
// 7,500 of them, 13 to 23 ms of some 130 ms CPU on the build VM. So allocations below 32 MiB
// come from the heap, which is never trimmed and grows 64 MiB at a time, and the heap asks for
// transparent huge pages (THP "madvise" mode, Debian's default): under 900 faults remain. Only
// the memory layout changes, not a result; without glibc or THP nothing happens.
void prefer_a_huge_page_heap() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the largest glibc accepts on 64-bit
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
  void* const start = sbrk(0);
  void* volatile grow = std::malloc(1 << 20);  // volatile: an unused malloc/free pair is elided
  std::free(grow);
  void* const end = sbrk(0);
  void* const failed = reinterpret_cast<void*>(-1);
  if (start == failed || end == failed) return;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  const std::uintptr_t from =
      (reinterpret_cast<std::uintptr_t>(start) + kHugePage - 1) & ~(kHugePage - 1);
  const auto to = reinterpret_cast<std::uintptr_t>(end);
  if (to > from) madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cgw::calib;
  prefer_a_huge_page_heap();
  CLI::App app{
      "Estimate the installation misalignment (alpha, beta) of a compass from a swing: the "
      "carrier turned about its own z axis in one plane while the compass logged its field.\n"
      "Prints one JSON object on stdout. Exit status 0 good/poor, 3 rejected, 2 bad input.",
      "compass-calibrate"};
  std::string input;
  std::string method_name = "plane";
  EstimatorOptions opts;
  bool skip_invalid = false;
  bool verbose = false;
  std::string plot;
  std::string field_unit = "input units";
  app.add_option("input", input,
                 "CSV file with a header row (mx,my,mz required), a candump -L log, or - for "
                 "stdin")
      ->required();
  app.add_option("--method", method_name, "estimator: plane (one-step TLS, default) or paper")
      ->check(CLI::IsMember({"plane", "paper"}));
  app.add_option("--max-iterations", opts.max_iterations, "paper method: iteration limit")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--tolerance", opts.tolerance_deg,
                 "paper method: stop when both increments are below DEG")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-angle", opts.max_angle_deg,
                 "reject when |alpha| or |beta| exceeds DEG (angles_out_of_range)")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  app.add_flag("--skip-invalid", skip_invalid,
               "skip malformed rows (counted in skipped_rows) instead of failing");
  app.add_option("--plot", plot, "write an SVG figure of the data and the result to FILE.svg");
  auto* field_unit_opt = app.add_option("--field-unit", field_unit,
                                        "unit of mx,my,mz for the plot's axis labels, e.g. uT")
                             ->capture_default_str();
  bool candump = false;
  int node_id = 0;
  bool extended_ids = false;
  app.add_flag("--candump", candump,
               "the input is a candump -L log: its CompassFieldRaw frames are the samples "
               "(detected by itself when the first line is a candump -L frame)");
  auto* node_opt = app.add_option("--node-id", node_id, "candump log: the gateway's node id")
                       ->check(CLI::Range(0, int{cgw::can::kMaxExtendedNodeId}))
                       ->capture_default_str();
  app.add_flag("--extended-ids", extended_ids, "candump log: the gateway used 29-bit IDs");
  std::string profile = "native";
  app.add_option("--profile", profile,
                 "candump log: the gateway's network profile; with nmea2000 or j1939 --node-id "
                 "is its source address (default 35 and 128, the profiles' preferred addresses)")
      ->check(CLI::IsMember({"native", "nmea2000", "j1939"}))
      ->capture_default_str();
  int manufacturer_code = cgw::can::n2k::kDefaultManufacturerCode;
  app.add_option("--manufacturer-code", manufacturer_code,
                 "candump log, nmea2000: the manufacturer code of the proprietary PGNs")
      ->check(CLI::Range(0, 2046))
      ->capture_default_str();
  app.add_flag("-v,--verbose", verbose, "human-readable summary and every skipped row on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  opts.method = *method_from_string(method_name);

  if (profile != "native" && !*node_opt)
    node_id = profile == "nmea2000" ? cgw::can::n2k::kDefaultGatewayAddress
                                    : cgw::can::j1939::kDefaultGatewayAddress;
  if (profile == "native" && !extended_ids && node_id > cgw::can::kMaxStandardNodeId) {
    std::cerr << "compass-calibrate: --node-id " << node_id << " needs --extended-ids\n";
    return kExitBadInput;
  }
  if (!candump) {
    candump =
        input == "-" ? std::cin.peek() == '(' : cli::looks_like_candump_log(first_text_line(input));
  }
  std::ifstream file;
  std::istream* in = &std::cin;
  if (input != "-") {
    file.open(input);
    if (!file) {
      std::cerr << "compass-calibrate: cannot open '" << input << "': " << std::strerror(errno)
                << "\n";
      return kExitBadInput;
    }
    in = &file;
  }
  cli::CsvResult csv;
  if (candump) {
    const auto address = static_cast<std::uint8_t>(node_id);
    const auto mfr = static_cast<std::uint16_t>(manufacturer_code);
    const auto adapter =
        profile == "nmea2000" ? cgw::ctl::make_nmea2000_profile(address, mfr)
        : profile == "j1939"
            ? cgw::ctl::make_j1939_profile(address, mfr)
            : cgw::ctl::make_native_profile(cgw::can::default_scheme(extended_ids, address));
    cli::CandumpSwing swing = cli::read_candump_swing(*in, *adapter);
    if (verbose) {
      std::cerr << "compass-calibrate: candump log: " << swing.data.samples.size()
                << " CompassFieldRaw samples of node " << node_id << ", " << swing.data.skipped_rows
                << " not available, " << swing.other_frames << " other frames, " << swing.unparsable
                << " unparsable lines\n";
    }
    if (swing.data.samples.empty()) {
      std::cerr << "compass-calibrate: " << input << ": no CompassFieldRaw frames of node "
                << node_id
                << (profile != "native" ? " (" + profile + ")"
                    : extended_ids      ? std::string(" (29-bit IDs)")
                                        : std::string(" (11-bit IDs)"))
                << " in " << swing.lines << " lines\n";
      return kExitBadInput;
    }
    csv.ok = true;
    csv.data = std::move(swing.data);
    if (field_unit_opt->count() == 0) field_unit = "uT";
  } else {
    csv = cli::read_calibration_csv(*in, skip_invalid);
  }
  const std::string source = input == "-" ? "<stdin>" : input;
  if (!csv.ok) {
    std::cerr << "compass-calibrate: " << source << ": " << csv.error.message << "\n";
    return kExitBadInput;
  }
  if (verbose) {
    for (const auto& e : csv.data.skipped) {
      std::cerr << "compass-calibrate: " << source << ": skipped " << e.message << "\n";
    }
  }
  if (csv.data.samples.empty()) {
    std::cerr << "compass-calibrate: " << source << ": no data rows"
              << (csv.data.skipped_rows ? " (all " + std::to_string(csv.data.skipped_rows) +
                                              " rows were invalid and skipped)"
                                        : std::string())
              << "\n";
    return kExitBadInput;
  }

  const CalibrationResult result = estimate(csv.data.samples, opts);
  std::cout << cli::result_to_json(result, csv.data.skipped_rows).dump(2) << std::endl;

  if (verbose) {
    std::cerr << "compass-calibrate: " << to_string(result.quality) << ": alpha "
              << rad_to_deg(result.misalignment.alpha_rad) << " deg, beta "
              << rad_to_deg(result.misalignment.beta_rad) << " deg, coverage "
              << result.coverage_deg << " deg\n";
    if (result.deviation) {
      std::cerr << "compass-calibrate: predicted peak heading error "
                << result.deviation->peak_error_before_deg << " deg without, "
                << result.deviation->peak_error_after_deg << " deg with the iron correction\n";
    }
  }
  if (!plot.empty()) {
    std::ofstream out(plot);
    const std::string name = source.substr(source.find_last_of('/') + 1);
    out << cli::render_calibration_svg(csv.data.samples, result,
                                       {"compass-calibrate: " + name, field_unit, {}});
    out.close();
    if (!out) {
      std::cerr << "compass-calibrate: cannot write plot '" << plot << "': " << std::strerror(errno)
                << "\n";
      return kExitBadInput;
    }
  }
  return result.quality == Quality::rejected ? kExitRejected : kExitOk;
}
