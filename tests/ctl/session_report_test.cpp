// The compass-ctl calibration report: raw field frames recorded, estimated again with the calib
// library, drawn with the shared figure, the gateway's answer in the table; SVG or HTML.
#include "tools/compass-ctl/session_report.hpp"

#include <gtest/gtest.h>

#include "calib/units.hpp"
#include "tests/calib/swing_simulator.hpp"

namespace cgw::ctl {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace session_report_test {
namespace {

std::vector<calib::CalibrationSample> recorded_swing() {
  calib::test::SwingSpec spec;
  spec.mounting = {calib::deg_to_rad(2.0), calib::deg_to_rad(-1.0)};
  spec.radius = 20.0;
  spec.axial = 45.0;
  spec.samples = 300;
  spec.noise = 0.05;
  SessionRecorder rec;
  std::uint8_t counter = 0;
  double t = 0;
  for (const auto& s : calib::test::simulate_swing(spec)) {
    // Through the wire's 0.01 µT resolution, as the frames carry it.
    const auto f = can::encode(can::CompassFieldRawMsg{s.field_sensor.x(), s.field_sensor.y(),
                                                       s.field_sensor.z(), counter},
                               can::default_scheme(false, 0));
    rec.add(*can::decode<can::CompassFieldRawMsg>(f, can::default_scheme(false, 0)), t);
    counter = can::next_counter(counter);
    t += 0.1;
  }
  rec.add(can::CompassFieldRawMsg{std::nullopt, 1.0, 2.0, 0}, t);  // not a sample
  return rec.samples();
}

TEST(SessionReport, EstimatesTheRecordedSwingAndShowsTheGatewaysAnswer) {
  const auto samples = recorded_swing();
  ASSERT_EQ(samples.size(), 300u);
  can::CalibrationResultMsg gw{2.001, -0.999, 0.01, 0.01, can::Quality::good, false};
  can::CalibrationStatusMsg st{can::CalibrationState::ready, 100.0, 360.0, 300, can::Reason::none};
  const auto rep = render_session_report(samples, gw, st, "report", ReportFormat::svg);
  EXPECT_NEAR(calib::rad_to_deg(rep.local.misalignment.alpha_rad), 2.0, 0.05);
  EXPECT_NEAR(calib::rad_to_deg(rep.local.misalignment.beta_rad), -1.0, 0.05);
  EXPECT_EQ(rep.text.rfind("<?xml", 0), 0u);
  EXPECT_NE(rep.text.find("Z against X"), std::string::npos);
  EXPECT_NE(rep.text.find("gateway \u03b1, \u03b2"), std::string::npos);
  EXPECT_NE(rep.text.find("2.001\u00b0, -0.999\u00b0"), std::string::npos);
  EXPECT_NE(rep.text.find("300 CompassFieldRaw"), std::string::npos);
}

TEST(SessionReport, HtmlIsOneFileWithTheSvgInline) {
  const auto samples = recorded_swing();
  can::CalibrationStatusMsg st{can::CalibrationState::failed, 40.0, 150.0, 120,
                               can::Reason::insufficient_coverage};
  const auto rep = render_session_report(samples, std::nullopt, st, "a <b> c", ReportFormat::html);
  EXPECT_EQ(rep.text.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(rep.text.find("<svg"), std::string::npos);
  EXPECT_EQ(rep.text.find("<?xml"), std::string::npos);
  EXPECT_NE(rep.text.find("a &lt;b&gt; c"), std::string::npos);
  EXPECT_NE(rep.text.find("only 150° of the circle covered"), std::string::npos);
  EXPECT_EQ(report_format_for("x/report.html"), ReportFormat::html);
  EXPECT_EQ(report_format_for("report.svg"), ReportFormat::svg);
}

}  // namespace
}  // namespace session_report_test

}  // namespace cgw::ctl
