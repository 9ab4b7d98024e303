// What `compass-ctl calibrate` shows while the gateway collects: on a non-terminal one line per
// 10 % of progress (ProgressLines); on a terminal a screen redrawn in place with a coverage bar
// and a compass rose of the 16 heading sectors (22.5° each) the carrier has pointed into
// (SectorRose, render_progress_screen). Pure: values in, text out. Headings in degrees
// clockwise from north, as CompassHeading carries them.
#pragma once

#include <bitset>
#include <cstddef>
#include <optional>
#include <string>

#include "can/messages.hpp"

namespace cgw::ctl {

struct ProgressSnapshot {
  can::CalibrationStatusMsg status;
  std::optional<double> heading_deg;  // current heading
  std::optional<double> time_left_s;  // of the session
};

// One line per decile of Progress reached (0 %, 10 %, ... 100 %) while collecting, and by the
// status that ends the collection (Computing or Ready, which carries the final progress); a
// status that skips deciles gives one line for the highest reached.
class ProgressLines {
 public:
  std::optional<std::string> on_status(const ProgressSnapshot& s);

 private:
  int last_decile_ = -1;
};

std::string progress_line(const ProgressSnapshot& s);

inline constexpr std::size_t kRoseSectors = 16;
class SectorRose {
 public:
  void add(double heading_deg);
  bool covered(std::size_t sector) const { return sectors_.test(sector); }
  std::size_t count() const { return sectors_.count(); }
  static std::size_t sector_of(double heading_deg);

 private:
  std::bitset<kRoseSectors> sectors_;
};

// The rose as text: 9 lines, N up, covered sectors ●, others ·, the current heading's ◉.
std::string render_rose(const SectorRose& rose, std::optional<double> heading_deg, bool color);

std::string render_bar(double fraction, std::size_t width);

std::string render_progress_screen(const ProgressSnapshot& s, const SectorRose& rose,
                                   const std::string& title, bool color);

// Text that replaces the previous `previous_lines` lines of the terminal with `text`.
std::string redraw_in_place(std::size_t previous_lines, const std::string& text);
std::size_t line_count(const std::string& text);

}  // namespace cgw::ctl
