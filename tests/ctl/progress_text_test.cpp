// compass-ctl calibrate's progress output: the non-terminal lines (one per 10 % of progress)
// against a golden file, the compass rose of covered sectors and the in-place redraw.
#include "tools/compass-ctl/progress_text.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/test_paths.hpp"

namespace cgw::ctl {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace progress_text_test {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A swing as the gateway reports it: a status every 0.5 s while a carrier turns at 22.5°/s
// (coverage = heading turned, progress = coverage / 360), then Computing and Ready.
std::vector<ProgressSnapshot> scripted_swing() {
  std::vector<ProgressSnapshot> out;
  for (int i = 0; i <= 34; ++i) {
    const double t = 0.5 * i;
    const double turned = std::min(360.0, 22.5 * t);
    ProgressSnapshot s;
    s.status.state = can::CalibrationState::collecting;
    s.status.progress_pct = std::floor(turned / 360.0 * 200.0) / 2.0;  // the wire's 0.5 % steps
    s.status.coverage_deg = turned;
    s.status.samples = static_cast<std::uint32_t>(10 * t);
    s.heading_deg = std::fmod(40.0 + 22.5 * t, 360.0);
    s.time_left_s = 120.0 - t;
    out.push_back(s);
  }
  ProgressSnapshot done = out.back();
  done.status.state = can::CalibrationState::ready;
  out.push_back(done);
  return out;
}

TEST(ProgressLines, OneLinePerTenPercentMatchesTheGoldenFile) {
  ProgressLines lines;
  std::string got;
  for (const auto& s : scripted_swing()) {
    if (auto l = lines.on_status(s)) got += *l + "\n";
  }
  const std::string path = cgw::test::source_dir() + "/tests/data/ctl/progress_lines.golden";
  if (std::getenv("CGW_UPDATE_GOLDEN")) std::ofstream(path) << got;
  EXPECT_EQ(got, read_file(path));
  // 0 %, 10 %, ... 100 %: eleven lines.
  EXPECT_EQ(line_count(got), 11u);
}

TEST(ProgressLines, AJumpOverSeveralDecilesGivesOneLine) {
  ProgressLines lines;
  ProgressSnapshot s;
  s.status.state = can::CalibrationState::collecting;
  s.status.progress_pct = 5.0;
  EXPECT_TRUE(lines.on_status(s));
  s.status.progress_pct = 47.0;
  EXPECT_TRUE(lines.on_status(s));
  s.status.progress_pct = 49.5;
  EXPECT_FALSE(lines.on_status(s));
  s.status.state = can::CalibrationState::computing;  // the collection ended at 100 %
  s.status.progress_pct = 100.0;
  EXPECT_TRUE(lines.on_status(s));
  s.status.state = can::CalibrationState::ready;
  EXPECT_FALSE(lines.on_status(s));  // 100 % was said
  ProgressLines fresh;
  s.status.state = can::CalibrationState::idle;
  EXPECT_FALSE(fresh.on_status(s));  // no session
}

TEST(ProgressLines, AHeadingJustBelow360IsShownAsZero) {
  ProgressSnapshot s;
  s.status.state = can::CalibrationState::collecting;
  s.status.progress_pct = 0.0;
  s.heading_deg = 359.96;
  EXPECT_NE(progress_line(s).find("heading 0.0°"), std::string::npos) << progress_line(s);
}

TEST(SectorRose, SixteenSectorsFromHeadings) {
  EXPECT_EQ(SectorRose::sector_of(0.0), 0u);
  EXPECT_EQ(SectorRose::sector_of(22.49), 0u);
  EXPECT_EQ(SectorRose::sector_of(22.5), 1u);
  EXPECT_EQ(SectorRose::sector_of(359.99), 15u);
  EXPECT_EQ(SectorRose::sector_of(-10.0), 15u);
  SectorRose rose;
  for (double h = 0; h < 180.0; h += 5.0)
    rose.add(h);
  EXPECT_EQ(rose.count(), 8u);
  const std::string text = render_rose(rose, 90.0, false);
  std::size_t covered = 0, open = 0, here = 0;
  for (std::size_t i = 0; (i = text.find("●", i)) != std::string::npos; ++i)
    ++covered;
  for (std::size_t i = 0; (i = text.find("·", i)) != std::string::npos; ++i)
    ++open;
  for (std::size_t i = 0; (i = text.find("◉", i)) != std::string::npos; ++i)
    ++here;
  EXPECT_EQ(covered, 7u);  // 8 covered, one of them is the current heading's
  EXPECT_EQ(open, 8u);
  EXPECT_EQ(here, 1u);
  EXPECT_EQ(line_count(text), 9u);
  EXPECT_EQ(text.find("\x1b"), std::string::npos);  // no colour asked for
  EXPECT_NE(render_rose(rose, 90.0, true).find("\x1b[32m"), std::string::npos);
}

TEST(ProgressScreen, ShowsBarCoverageAdviceAndRedrawsInPlace) {
  auto s = scripted_swing()[16];  // 8 s: 180° turned
  SectorRose rose;
  rose.add(100.0);
  const std::string screen = render_progress_screen(s, rose, "title", false);
  EXPECT_NE(screen.find(render_bar(0.5, 30)), std::string::npos);
  EXPECT_NE(screen.find(" 50 %"), std::string::npos);
  EXPECT_NE(screen.find("only 180° of the circle covered — keep turning"), std::string::npos);
  EXPECT_NE(screen.find("112 s"), std::string::npos);
  EXPECT_EQ(render_bar(0.5, 4), "[██░░]");
  EXPECT_EQ(redraw_in_place(0, "a\n"), "a\n");
  EXPECT_EQ(redraw_in_place(3, "a\n"), "\x1b[3F\x1b[Ja\n");
}

}  // namespace
}  // namespace progress_text_test

}  // namespace cgw::ctl
