#include "tools/compass-ctl/progress_text.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "can/number_text.hpp"
#include "tools/compass-ctl/ctl_words.hpp"

namespace cgw::ctl {

namespace {

std::string whole(double v) {
  return std::to_string(static_cast<long>(std::lround(v)));
}

// 359.96° is shown as 0.0°, not 360.0°.
std::string heading_text(double deg) {
  double r = std::round(deg * 10.0) / 10.0;
  if (r >= 360.0) r -= 360.0;
  return can::fixed_decimal(r, 1) + "°";
}

constexpr const char* kGreen = "\x1b[32m";
constexpr const char* kBold = "\x1b[1m";
constexpr const char* kReset = "\x1b[0m";

}  // namespace

std::string progress_line(const ProgressSnapshot& s) {
  std::string line = "progress " + (s.status.progress_pct ? whole(*s.status.progress_pct) : "?") +
                     " %, coverage " +
                     (s.status.coverage_deg ? whole(*s.status.coverage_deg) + "°" : "?") +
                     ", samples " + (s.status.samples ? std::to_string(*s.status.samples) : "?") +
                     ", heading " + (s.heading_deg ? heading_text(*s.heading_deg) : "n/a");
  if (s.time_left_s) line += ", " + whole(std::max(0.0, *s.time_left_s)) + " s left";
  return line;
}

std::optional<std::string> ProgressLines::on_status(const ProgressSnapshot& s) {
  // The status that ends the collection (Computing, then Ready) carries the last progress.
  const auto st = s.status.state;
  if ((st != can::CalibrationState::collecting && st != can::CalibrationState::computing &&
       st != can::CalibrationState::ready) ||
      !s.status.progress_pct) {
    return std::nullopt;
  }
  const int decile = static_cast<int>(std::floor(*s.status.progress_pct / 10.0 + 1e-9));
  if (decile <= last_decile_) return std::nullopt;
  last_decile_ = decile;
  return progress_line(s);
}

std::size_t SectorRose::sector_of(double heading_deg) {
  double h = std::fmod(heading_deg, 360.0);
  if (h < 0) h += 360.0;
  const auto i = static_cast<std::size_t>(std::floor(h / (360.0 / kRoseSectors)));
  return i % kRoseSectors;
}

void SectorRose::add(double heading_deg) {
  if (std::isfinite(heading_deg)) sectors_.set(sector_of(heading_deg));
}

std::string render_rose(const SectorRose& rose, std::optional<double> heading_deg, bool color) {
  constexpr int kRows = 9, kCols = 17, kCy = 4, kCx = 8;
  std::vector<std::array<std::string, kCols>> grid(kRows);
  for (auto& row : grid)
    row.fill(" ");
  grid[0][kCx] = "N";
  grid[kRows - 1][kCx] = "S";
  grid[kCy][0] = "W";
  grid[kCy][kCols - 1] = "E";
  // kRoseSectors stands for "no current heading" (a GCC 12 false positive rules out optional).
  const std::size_t current = heading_deg ? SectorRose::sector_of(*heading_deg) : kRoseSectors;
  for (std::size_t i = 0; i < kRoseSectors; ++i) {
    // Each sector's mark sits at its middle direction on an ellipse twice as wide as high
    // (terminal cells are about twice as high as wide).
    const double mid = (static_cast<double>(i) + 0.5) * (2.0 * M_PI / kRoseSectors);
    const int col = kCx + static_cast<int>(std::lround(6.0 * std::sin(mid)));
    const int row = kCy - static_cast<int>(std::lround(3.0 * std::cos(mid)));
    std::string mark;
    if (current == i) {
      mark = color ? std::string(kBold) + "◉" + kReset : "◉";
    } else if (rose.covered(i)) {
      mark = color ? std::string(kGreen) + "●" + kReset : "●";
    } else {
      mark = "·";
    }
    grid[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)] = mark;
  }
  std::string out;
  for (const auto& row : grid) {
    std::string line;
    for (const auto& cell : row)
      line += cell;
    while (!line.empty() && line.back() == ' ')
      line.pop_back();
    out += "    " + line + "\n";
  }
  return out;
}

std::string render_bar(double fraction, std::size_t width) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  const auto full = static_cast<std::size_t>(std::lround(f * static_cast<double>(width)));
  std::string bar = "[";
  for (std::size_t i = 0; i < width; ++i)
    bar += i < full ? "█" : "░";
  return bar + "]";
}

std::string render_progress_screen(const ProgressSnapshot& s, const SectorRose& rose,
                                   const std::string& title, bool color) {
  const auto& st = s.status;
  std::string out = title + "\n";
  out += "  state      " + state_words(st.state) + "\n";
  const double pct = st.progress_pct.value_or(0.0);
  out += "  progress   " + render_bar(pct / 100.0, 30) + " " + whole(pct) + " %\n";
  out += "  coverage   " + (st.coverage_deg ? whole(*st.coverage_deg) + "° of 360°" : "?");
  if (st.state == can::CalibrationState::collecting && st.coverage_deg &&
      *st.coverage_deg < 359.5) {
    out += "  (" + reason_words(can::Reason::insufficient_coverage, st.coverage_deg, true) + ")";
  }
  out += "\n";
  out += "  samples    " + (st.samples ? std::to_string(*st.samples) : "?") + "\n";
  out += "  heading    " + (s.heading_deg ? heading_text(*s.heading_deg) : "n/a") + "\n";
  out +=
      "  time left  " + (s.time_left_s ? whole(std::max(0.0, *s.time_left_s)) + " s" : "?") + "\n";
  out += "  sectors    " + std::to_string(rose.count()) + " of " + std::to_string(kRoseSectors) +
         " pointed into\n";
  out += render_rose(rose, s.heading_deg, color);
  return out;
}

std::size_t line_count(const std::string& text) {
  std::size_t n = 0;
  for (char c : text)
    n += c == '\n';
  return n;
}

std::string redraw_in_place(std::size_t previous_lines, const std::string& text) {
  if (previous_lines == 0) return text;
  // Cursor up to the first line of the previous screen, clear to the end, draw again.
  return "\x1b[" + std::to_string(previous_lines) + "F\x1b[J" + text;
}

}  // namespace cgw::ctl
