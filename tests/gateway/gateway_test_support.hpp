// Helpers shared by the gateway core tests: a private temp directory per test, file helpers,
// and a typical calibration record.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "calib/units.hpp"
#include "gateway/calibration/calibration_record.hpp"
#include "gateway/persistence/utc_time_text.hpp"
#include "tests/support/test_paths.hpp"

namespace cgw::gateway::test {

// A fresh directory under the test temp dir, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("cgw_") + info->test_suite_name() + "_" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';  // parameterised test names
    }
    path_ = std::filesystem::path(::testing::TempDir()) / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

inline std::filesystem::path golden(const std::string& name) {
  return std::filesystem::path(cgw::test::source_dir()) / "tests/data/gateway" / name;
}

inline SensorIdentity golden_identity() {
  return {"hmr3300", "/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A10K1234-if00-port0"};
}

inline SystemTime utc(const char* text) {
  const auto t = parse_utc(text);
  EXPECT_TRUE(t.has_value()) << text;
  return t.value_or(SystemTime{});
}

inline CalibrationRecord sample_record(double alpha_deg = 1.5, double beta_deg = -0.75) {
  CalibrationRecord r;
  r.identity = golden_identity();
  r.method = calib::Method::plane;
  r.misalignment = {calib::deg_to_rad(alpha_deg), calib::deg_to_rad(beta_deg)};
  r.sigma_alpha_rad = calib::deg_to_rad(0.01);
  r.sigma_beta_rad = calib::deg_to_rad(0.02);
  r.quality = calib::Quality::good;
  r.samples = 300;
  r.coverage_deg = 360.0;
  return r;
}

}  // namespace cgw::gateway::test
