// compass-sim end to end, through a real pty and the gateway's SerialReader: a full swing in
// magnetometer output fed to the `plane` estimator (calib/estimate.hpp) recovers the injected
// alpha, beta within the predicted uncertainty; HMR3300 mode switching by commands; a simulated
// disconnect and return; NMEA faults.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "calib/estimate.hpp"
#include "calib/plane_fit.hpp"
#include "tests/serial/reader_harness.hpp"
#include "tests/serial/sim_process.hpp"
#include "tests/serial/test_pty.hpp"

namespace cgw::serial::test {
namespace {

using namespace std::chrono_literals;
constexpr double kDeg = std::numbers::pi / 180.0;

ReaderConfig reader_config(const std::string& link, Protocol p) {
  ReaderConfig c;
  c.device_path = link;
  c.parser.protocol = p;
  return c;
}

// The sensor-frame field columns of the simulator's truth CSV.
std::vector<Eigen::Vector3d> truth_fields(const std::string& path) {
  std::ifstream in(path);
  std::string row;
  std::getline(in, row);  // header
  std::vector<Eigen::Vector3d> out;
  while (std::getline(in, row)) {
    std::vector<std::string> cols;
    std::stringstream ss(row);
    std::string col;
    while (std::getline(ss, col, ',') && cols.size() < 11)
      cols.push_back(col);
    if (cols.size() < 11) continue;
    out.emplace_back(std::stod(cols[8]), std::stod(cols[9]), std::stod(cols[10]));
  }
  return out;
}

struct SwingCase {
  const char* name;
  Protocol protocol;
  std::vector<std::string> extra_args;
  double quantum_uT;  // output resolution of the field
};

class SimSwing : public ::testing::TestWithParam<SwingCase> {};

TEST_P(SimSwing, PlaneFitRecoversTheInjectedMisalignment) {
  const SwingCase& c = GetParam();
  TempDir dir;
  const std::string link = dir.path() + "/compass";
  const std::string truth = dir.path() + "/truth.csv";
  const double alpha_deg = 3.0, beta_deg = -2.0, noise_uT = 0.3, horizontal_uT = 25.0;
  std::vector<std::string> args{"--protocol",     std::string(protocol_name(c.protocol)),
                                "--link",         link,
                                "--truth",        truth,
                                "--seed",         "11",
                                "--alpha",        "3",
                                "--beta",         "-2",
                                "--horizontal",   "25",
                                "--vertical",     "40",
                                "--noise-uT",     "0.3",
                                "--noise-deg",    "0.1",
                                "--rate",         "8",
                                "--script",       "rotate 360 36",
                                "--duration",     "36",
                                "--time-scale",   "12",
                                "--start-on-open"};
  args.insert(args.end(), c.extra_args.begin(), c.extra_args.end());
  SimProcess sim(args);
  const auto first = sim.line(0, 5000ms);
  ASSERT_TRUE(first) << "compass-sim printed no slave path";
  EXPECT_EQ(first->text.rfind("/dev/pts/", 0), 0u) << first->text;

  ReaderHarness h(reader_config(link, c.protocol));
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  // The simulator ends after 36 simulated (3 wall) seconds: EOF -> disconnected.
  ASSERT_TRUE(h.wait_state(LinkState::disconnected, 1, 20000ms)) << "the swing did not end";
  EXPECT_EQ(sim.wait_exit(5000ms), 0);

  std::vector<calib::CalibrationSample> samples;
  for (const CompassSample& s : h.samples()) {
    if (!s.field_sensor_uT) continue;
    calib::CalibrationSample cs;
    cs.field_sensor = *s.field_sensor_uT;
    samples.push_back(cs);
  }
  const std::size_t n = samples.size();
  ASSERT_GE(n, 280u) << "a 36 s swing at 8 Hz has 288 epochs";
  const calib::CalibrationResult r = calib::estimate(samples);

  // docs/conventions.md: 1 sigma per angle ~ sigma / (R sqrt(N/2)), with the noise per axis
  // including the output quantisation (uniform: q^2 / 12).
  const double sigma_uT = std::sqrt(noise_uT * noise_uT + c.quantum_uT * c.quantum_uT / 12.0);
  const double predicted_rad = sigma_uT / (horizontal_uT * std::sqrt(static_cast<double>(n) / 2.0));
  const double err_alpha = r.misalignment.alpha_rad - alpha_deg * kDeg;
  const double err_beta = r.misalignment.beta_rad - beta_deg * kDeg;
  std::printf(
      "swing %s: N=%zu alpha=%.4f deg (err %+.4f) beta=%.4f deg (err %+.4f); predicted "
      "1-sigma %.4f deg, estimator's %.4f / %.4f deg; quality %s\n",
      c.name, n, r.misalignment.alpha_rad / kDeg, err_alpha / kDeg, r.misalignment.beta_rad / kDeg,
      err_beta / kDeg, predicted_rad / kDeg, r.sigma_alpha_rad / kDeg, r.sigma_beta_rad / kDeg,
      std::string(calib::to_string(r.quality)).c_str());
  EXPECT_EQ(r.method, calib::Method::plane);
  EXPECT_NE(r.quality, calib::Quality::rejected);
  // 4 sigma: a false failure once in ~16 000 runs per angle, with the seed fixed never.
  EXPECT_LT(std::abs(err_alpha), 4.0 * predicted_rad);
  EXPECT_LT(std::abs(err_beta), 4.0 * predicted_rad);
  // The estimator's own uncertainty agrees with the prediction.
  EXPECT_NEAR(r.sigma_alpha_rad / predicted_rad, 1.0, 0.35);
  EXPECT_NEAR(r.sigma_beta_rad / predicted_rad, 1.0, 0.35);

  // The truth file's noise-free sensor field lies exactly on the plane of M e_z.
  const std::vector<Eigen::Vector3d> t = truth_fields(truth);
  ASSERT_GE(t.size(), n);
  const auto exact = calib::fit_plane(t);
  ASSERT_TRUE(exact);
  EXPECT_NEAR(exact->misalignment.alpha_rad, alpha_deg * kDeg, 1e-6);
  EXPECT_NEAR(exact->misalignment.beta_rad, beta_deg * kDeg, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Protocols, SimSwing,
    ::testing::Values(SwingCase{"hmr3300_M", Protocol::hmr3300, {"--mode", "M"}, 1.0 / 150.0},
                      SwingCase{"hmr3000_xdr", Protocol::hmr3000, {"--sentences", "xdr"}, 0.01},
                      SwingCase{"os5000", Protocol::os5000, {}, 0.001}),
    [](const ::testing::TestParamInfo<SwingCase>& p) { return std::string(p.param.name); });

// The gateway's calibration pattern on an HMR3300: it starts in *H (the NVM default), is
// stopped, switched to *M, restarted, and later switched back the same way.
TEST(SimHmr3300, ModesSwitchedThroughThePty) {
  TempDir dir;
  const std::string link = dir.path() + "/compass";
  SimProcess sim({"--protocol", "hmr3300", "--link", link, "--rate", "40", "--seed", "2"});
  ASSERT_TRUE(sim.line(0, 5000ms));
  ReaderHarness h(reader_config(link, Protocol::hmr3300));
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= 5; }));

  const auto kinds = [&](std::size_t from) {
    int heading = 0, field = 0;
    const auto s = h.samples();
    for (std::size_t i = from; i < s.size(); ++i) {
      heading += s[i].heading_sensor_deg ? 1 : 0;
      field += s[i].field_sensor_uT ? 1 : 0;
    }
    return std::pair{heading, field};
  };
  EXPECT_EQ(kinds(0).second, 0) << "starts in *H";

  const auto switch_to = [&](const char* mode) {
    for (const char* cmd : {"*S", mode, "*S"}) {
      h.reader().send_command(cmd);
      std::this_thread::sleep_for(100ms);
    }
    std::this_thread::sleep_for(200ms);
    return h.sample_count();
  };
  const std::size_t m_from = switch_to("*M");
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= m_from + 10; }));
  EXPECT_EQ(kinds(m_from).first, 0);
  EXPECT_GE(kinds(m_from).second, 10);
  const std::size_t h_from = switch_to("*H");
  ASSERT_TRUE(h.wait([&] { return h.sample_count() >= h_from + 10; }));
  EXPECT_EQ(kinds(h_from).second, 0);
  EXPECT_GE(kinds(h_from).first, 10);
  EXPECT_EQ(h.reader().counters().commands_written, 6u);
  EXPECT_EQ(h.reader().counters().rejected_total(), 0u);
}

TEST(SimHmr3300, DisconnectAndReturnAtTheSameLink) {
  TempDir dir;
  const std::string link = dir.path() + "/compass";
  SimProcess sim({"--protocol", "hmr3300", "--link", link, "--rate", "20", "--start-on-open",
                  "--disconnect-after", "1.0", "--disconnect-pause", "1.5"});
  const auto first = sim.line(0, 5000ms);
  ASSERT_TRUE(first);
  ReaderHarness h(reader_config(link, Protocol::hmr3300));
  ASSERT_TRUE(h.wait_state(LinkState::connected));
  ASSERT_TRUE(h.wait_state(LinkState::disconnected, 1, 5000ms));
  const auto second = sim.line(1, 5000ms);  // the new slave path: the device is back
  ASSERT_TRUE(second) << "no second slave path";
  const auto reconnected = h.wait_state(LinkState::connected, 2, 5000ms);
  ASSERT_TRUE(reconnected);
  const double ms = ms_between(second->at, *reconnected);
  // The simulator links the new pty before printing its path, so this can be slightly negative.
  std::printf(
      "compass-sim disconnect: %s -> %s, reader reconnected %.1f ms after the new path line "
      "reached the test\n",
      first->text.c_str(), second->text.c_str(), ms);
  EXPECT_LT(ms, 1000.0);
  const std::size_t before = h.sample_count();
  EXPECT_TRUE(h.wait([&] { return h.sample_count() >= before + 5; }));
  EXPECT_EQ(h.reader().counters().reconnects, 1u);
}

TEST(SimNmea, ChecksumFaultsAndGarbageAreRejectedValidLinesArrive) {
  TempDir dir;
  const std::string link = dir.path() + "/compass";
  // --variation: without it HDT is null (no_value), as on a real HMR3000.
  SimProcess sim({"--protocol", "nmea", "--link", link, "--rate", "25", "--seed", "4",
                  "--variation", "2.5", "--bad-checksum-prob", "0.2", "--garbage-rate", "300",
                  "--start-on-open", "--duration", "4"});
  ASSERT_TRUE(sim.line(0, 5000ms));
  ReaderHarness h(reader_config(link, Protocol::nmea));
  ASSERT_TRUE(h.wait_state(LinkState::disconnected, 1, 20000ms));
  const ReaderCounters c = h.reader().counters();
  const std::uint64_t other_source = c.rejected_for(RejectReason::other_heading_source);
  const double lines = static_cast<double>(
      c.lines_accepted + c.rejected_for(RejectReason::bad_checksum) + other_source);
  std::printf(
      "nmea faults: %llu accepted, %llu bad checksum (%.1f%%), %llu of the other heading "
      "sentences, %llu other rejections\n",
      static_cast<unsigned long long>(c.lines_accepted),
      static_cast<unsigned long long>(c.rejected_for(RejectReason::bad_checksum)),
      100.0 * static_cast<double>(c.rejected_for(RejectReason::bad_checksum)) / lines,
      static_cast<unsigned long long>(other_source),
      static_cast<unsigned long long>(c.rejected_total() -
                                      c.rejected_for(RejectReason::bad_checksum) - other_source));
  // 4 s x 25 Hz x 4 sentences (HDG, HDM, HDT, XDR) = 400 lines, 20 % with a wrong checksum. The
  // three heading sentences are one compass's: the reader uses the first one it sees
  // (heading_source.hpp), so about 80 valid lines each of XDR and that one are accepted.
  EXPECT_GT(c.lines_accepted, 130u);
  EXPECT_GT(other_source, 130u);
  EXPECT_GE(lines, 390.0);
  EXPECT_EQ(c.rejected_for(RejectReason::no_value), 0u);
  EXPECT_NEAR(static_cast<double>(c.rejected_for(RejectReason::bad_checksum)) / lines, 0.2, 0.07);
  EXPECT_GT(c.rejected_for(RejectReason::non_printable), 0u);
}

// The script's remount and disturb, as the running simulator applies them: the truth CSV's
// alpha_deg, beta_deg and disturbance_uT change at their moments, and the sensor-frame field
// with them (issue 15).
TEST(SimScript, RemountAndDisturbTakeEffectInTheTruthCsv) {
  TempDir dir;
  const std::string link = dir.path() + "/compass";
  const std::string truth = dir.path() + "/truth.csv";
  SimProcess sim(
      {"--protocol",     "hmr3300", "--mode",       "M",
       "--link",         link,      "--truth",      truth,
       "--rate",         "8",       "--alpha",      "1",
       "--beta",         "0",       "--script",     "wait 2; remount 2.5 -1; disturb 5 1; wait 3",
       "--duration",     "4",       "--time-scale", "4",
       "--start-on-open"});
  ASSERT_TRUE(sim.line(0, 5000ms));
  ReaderHarness h(reader_config(link, Protocol::hmr3300));
  ASSERT_TRUE(h.wait_state(LinkState::disconnected, 1, 20000ms));
  EXPECT_EQ(sim.wait_exit(5000ms), 0);
  std::ifstream in(truth);
  std::string row;
  std::getline(in, row);
  int before = 0, disturbed = 0, after = 0;
  while (std::getline(in, row)) {
    std::vector<std::string> cols;
    std::stringstream ss(row);
    std::string col;
    while (std::getline(ss, col, ',') && cols.size() < 14)
      cols.push_back(col);
    ASSERT_EQ(cols.size(), 14u) << row;
    const double t = std::stod(cols[0]), alpha = std::stod(cols[11]), beta = std::stod(cols[12]);
    const double dist = std::stod(cols[13]);
    if (t < 2.0) {
      ++before;
      EXPECT_DOUBLE_EQ(alpha, 1.0) << row;
      EXPECT_DOUBLE_EQ(dist, 0.0) << row;
    } else {
      EXPECT_DOUBLE_EQ(alpha, 2.5) << row;
      EXPECT_DOUBLE_EQ(beta, -1.0) << row;
      if (t < 3.0) {
        ++disturbed;
        EXPECT_DOUBLE_EQ(dist, 5.0) << row;
      } else {
        ++after;
        EXPECT_DOUBLE_EQ(dist, 0.0) << row;
      }
    }
  }
  EXPECT_GE(before, 12);
  EXPECT_GE(disturbed, 6);
  EXPECT_GE(after, 6);
}

}  // namespace
}  // namespace cgw::serial::test
