#include "tools/calibration-plot/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "calib/deviation.hpp"
#include "calib/units.hpp"

namespace cgw::calib::cli {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

constexpr const char* kBefore = "#1f77b4";                                 // blue
constexpr const char* kAfter = "#d62728";                                  // red
constexpr const char* kAxisColour[3] = {"#1f77b4", "#2ca02c", "#d62728"};  // X, Y, Z
constexpr const char* kFont = "font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\"";

std::string fmt(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void pad() {
    if (!std::isfinite(lo)) {
      lo = 0.0;
      hi = 1.0;
    }
    double span = hi - lo;
    const double mag = std::max(std::abs(lo), std::abs(hi));
    if (span < 1e-9 * std::max(mag, 1.0)) span = std::max(mag * 1e-3, 1e-6);
    const double mid = (lo + hi) / 2.0;
    lo = mid - span * 0.55;
    hi = mid + span * 0.55;
  }
};

// Ticks at 1, 2, 2.5, 5 x 10^k steps, four to seven per axis.
std::vector<double> ticks(const Range& r) {
  const double raw = (r.hi - r.lo) / 6.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  }
  std::vector<double> out;
  for (double t = std::ceil(r.lo / step) * step; t <= r.hi + 1e-9 * step; t += step) {
    out.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return out;
}

struct Series {
  std::string label;
  const char* colour;
  std::vector<double> x, y;
  bool line = false;  // polyline instead of dots
};

struct Panel {
  double left, top, width, height;  // the plot area in pixels
  std::string title, xlabel, ylabel;
  Range xr, yr;
  std::vector<Series> series;
};

double sx(const Panel& p, double x) {
  return p.left + (x - p.xr.lo) / (p.xr.hi - p.xr.lo) * p.width;
}
double sy(const Panel& p, double y) {
  return p.top + p.height - (y - p.yr.lo) / (p.yr.hi - p.yr.lo) * p.height;
}

void draw_panel(std::ostringstream& o, Panel p, int clip_id) {
  p.xr.pad();
  p.yr.pad();
  o << "<rect x=\"" << p.left << "\" y=\"" << p.top << "\" width=\"" << p.width << "\" height=\""
    << p.height << "\" fill=\"#ffffff\" stroke=\"#444\" stroke-width=\"1\"/>\n";
  o << "<text x=\"" << p.left << "\" y=\"" << p.top - 12
    << "\" font-size=\"16\" font-weight=\"bold\" " << kFont << ">" << xml_escape(p.title)
    << "</text>\n";
  for (double t : ticks(p.xr)) {
    const double x = sx(p, t);
    o << "<line x1=\"" << x << "\" y1=\"" << p.top << "\" x2=\"" << x << "\" y2=\""
      << p.top + p.height << "\" stroke=\"#e4e4e4\"/>\n";
    o << "<text x=\"" << x << "\" y=\"" << p.top + p.height + 17
      << "\" text-anchor=\"middle\" font-size=\"12\" " << kFont << ">" << fmt(t, 6) << "</text>\n";
  }
  for (double t : ticks(p.yr)) {
    const double y = sy(p, t);
    o << "<line x1=\"" << p.left << "\" y1=\"" << y << "\" x2=\"" << p.left + p.width << "\" y2=\""
      << y << "\" stroke=\"#e4e4e4\"/>\n";
    o << "<text x=\"" << p.left - 6 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\" font-size=\"12\" " << kFont << ">" << fmt(t, 6) << "</text>\n";
  }
  o << "<text x=\"" << p.left + p.width / 2 << "\" y=\"" << p.top + p.height + 38
    << "\" text-anchor=\"middle\" font-size=\"13\" " << kFont << ">" << xml_escape(p.xlabel)
    << "</text>\n";
  const double ylx = p.left - 62, yly = p.top + p.height / 2;
  o << "<text x=\"" << ylx << "\" y=\"" << yly << "\" text-anchor=\"middle\" font-size=\"13\" "
    << kFont << " transform=\"rotate(-90 " << ylx << " " << yly << ")\">" << xml_escape(p.ylabel)
    << "</text>\n";
  // Data, clipped to the plot area.
  o << "<clipPath id=\"c" << clip_id << "\"><rect x=\"" << p.left << "\" y=\"" << p.top
    << "\" width=\"" << p.width << "\" height=\"" << p.height << "\"/></clipPath>\n";
  o << "<g clip-path=\"url(#c" << clip_id << ")\">\n";
  for (const Series& s : p.series) {
    if (s.line) {
      o << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.6\" points=\"";
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        o << fixed(sx(p, s.x[i]), 1) << "," << fixed(sy(p, s.y[i]), 1) << " ";
      }
      o << "\"/>\n";
    } else {
      o << "<g fill=\"" << s.colour << "\" fill-opacity=\"0.7\">";
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        o << "<circle cx=\"" << fixed(sx(p, s.x[i]), 1) << "\" cy=\"" << fixed(sy(p, s.y[i]), 1)
          << "\" r=\"1.8\"/>";
      }
      o << "</g>\n";
    }
  }
  o << "</g>\n";
  // Legend: one row above the plot, right-aligned, outside the data.
  double lx = p.left + p.width;
  for (std::size_t i = p.series.size(); i-- > 0;) {
    const double w = 34.0 + 8.0 * static_cast<double>(p.series[i].label.size());
    lx -= w;
    const double y = p.top - 12;
    o << "<rect x=\"" << lx << "\" y=\"" << y - 9 << "\" width=\"18\" height=\"9\" fill=\""
      << p.series[i].colour << "\"/>\n";
    o << "<text x=\"" << lx + 23 << "\" y=\"" << y << "\" font-size=\"13\" " << kFont << ">"
      << xml_escape(p.series[i].label) << "</text>\n";
  }
}

}  // namespace

std::string render_calibration_svg(std::span<const CalibrationSample> samples,
                                   const CalibrationResult& r, const PlotLabels& labels) {
  const std::string& title = labels.title;
  const std::string unit = "(" + labels.field_unit + ")";
  const bool timed =
      !samples.empty() && std::all_of(samples.begin(), samples.end(), [](const auto& s) {
        return s.time_s.has_value() && std::isfinite(*s.time_s);
      });
  const std::string time_label = timed ? "time (s)" : "sample index";
  const std::size_t n = samples.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxPlotPoints - 1) / kMaxPlotPoints);
  std::vector<double> idx;
  std::vector<Eigen::Vector3d> before, after;
  for (std::size_t i = 0; i < n; i += stride) {
    const Eigen::Vector3d& m = samples[i].field_sensor;
    if (!m.allFinite()) continue;
    idx.push_back(timed ? *samples[i].time_s : static_cast<double>(i));
    before.push_back(m);
    after.push_back(to_body_frame(r.misalignment, m));
  }
  const auto component = [](const std::vector<Eigen::Vector3d>& v, int k) {
    std::vector<double> out;
    out.reserve(v.size());
    for (const auto& x : v)
      out.push_back(x(k));
    return out;
  };

  std::vector<std::pair<std::string, std::string>> rows = {
      {"method", std::string(to_string(r.method))},
      {"\u03b1 (about body y)", fixed(rad_to_deg(r.misalignment.alpha_rad), 4) + "\u00b0 \u00b1 " +
                                    fmt(rad_to_deg(r.sigma_alpha_rad), 2) + "\u00b0 (1\u03c3)"},
      {"\u03b2 (about body x)", fixed(rad_to_deg(r.misalignment.beta_rad), 4) + "\u00b0 \u00b1 " +
                                    fmt(rad_to_deg(r.sigma_beta_rad), 2) + "\u00b0 (1\u03c3)"},
      {"quality", std::string(to_string(r.quality))},
  };
  std::string reasons;
  for (Reason x : r.reasons)
    reasons += (reasons.empty() ? "" : ", ") + std::string(to_string(x));
  rows.emplace_back("reasons", reasons.empty() ? "none" : reasons);
  rows.emplace_back("samples", std::to_string(r.samples));
  rows.emplace_back("coverage", fixed(r.coverage_deg, 1) + "\u00b0 (largest gap " +
                                    fixed(r.largest_gap_deg, 1) + "\u00b0)");
  rows.emplace_back("radius R / plane offset",
                    fmt(r.radius, 5) + " / " + fmt(r.plane_offset, 5) + " " + labels.field_unit);
  rows.emplace_back("out-of-plane RMS",
                    fmt(r.residual_rms, 3) + "  (noise " + fmt(r.noise_sigma, 3) + ")");
  if (r.deviation) {
    const auto& d = *r.deviation;
    rows.emplace_back("deviation A B C D E", (d.a_deg ? fixed(*d.a_deg, 2) : std::string("n/a")) +
                                                 "  " + fixed(d.b_deg, 2) + "  " +
                                                 fixed(d.c_deg, 2) + "  " + fixed(d.d_deg, 2) +
                                                 "  " + fixed(d.e_deg, 2) + "\u00b0");
    rows.emplace_back("peak heading error", fixed(d.peak_error_before_deg, 2) + "\u00b0 without, " +
                                                fixed(d.peak_error_after_deg, 2) +
                                                "\u00b0 with the iron correction");
  } else {
    rows.emplace_back("in-plane iron", "not fitted (coverage too small)");
  }
  if (r.accel_check) {
    rows.emplace_back("accelerometer check",
                      "\u03b1 " + fixed(rad_to_deg(r.accel_check->misalignment.alpha_rad), 3) +
                          "\u00b0, \u03b2 " +
                          fixed(rad_to_deg(r.accel_check->misalignment.beta_rad), 3) +
                          "\u00b0 (differs by " +
                          fixed(rad_to_deg(r.accel_check->angle_between_rad), 3) + "\u00b0)");
  }
  rows.insert(rows.end(), labels.extra_rows.begin(), labels.extra_rows.end());

  constexpr double kW = 1400;
  const double pw = 520, ph = 250, col1 = 100, col2 = 760, rh = 25;
  const double row1 = 110, row2 = 110 + ph + 95, row3 = row2 + ph + 95;
  const double table_top = row3 - 22;
  const double row4 =
      std::max(row3 + ph, table_top + 28 + rh * static_cast<double>(rows.size())) + 95;
  const double row5 = row4 + ph + 95;
  const double kH = row5 + ph + 70;
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" viewBox=\"0 0 " << kW << " " << kH << "\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>\n"
    << "<text x=\"" << kW / 2 << "\" y=\"32\" text-anchor=\"middle\" font-size=\"22\" "
    << "font-weight=\"bold\" " << kFont << ">" << xml_escape(title) << "</text>\n"
    << "<text x=\"" << kW / 2
    << "\" y=\"56\" text-anchor=\"middle\" font-size=\"14\" fill=\"#444\" " << kFont
    << ">before: sensor frame as measured.   after: carrier (body) frame, m_b = M(\u03b1, "
       "\u03b2)^T m_s."
    << "   Field in " << xml_escape(labels.field_unit) << ".</text>\n";

  // Row 1: X-Z and Y-Z scatter.
  for (int k = 0; k < 2; ++k) {
    Panel p{
        k == 0 ? col1 : col2,          row1,        pw, ph, k == 0 ? "Z against X" : "Z against Y",
        (k == 0 ? "X " : "Y ") + unit, "Z " + unit, {}, {}, {}};
    Series b{"before", kBefore, component(before, k), component(before, 2)};
    Series a{"after", kAfter, component(after, k), component(after, 2)};
    for (const auto* s : {&b, &a}) {
      for (double v : s->x)
        p.xr.add(v);
      for (double v : s->y)
        p.yr.add(v);
    }
    p.series = {b, a};
    draw_panel(o, p, k);
  }
  // Row 2: the three components against time, before and after, on one scale.
  Range shared;
  for (const auto* v : {&before, &after}) {
    for (const auto& x : *v) {
      for (int k = 0; k < 3; ++k)
        shared.add(x(k));
    }
  }
  const char* names[3] = {"X", "Y", "Z"};
  for (int side = 0; side < 2; ++side) {
    const auto& data = side == 0 ? before : after;
    Panel p{side == 0 ? col1 : col2,
            row2,
            pw,
            ph,
            side == 0 ? "Components before compensation" : "Components after compensation",
            time_label,
            "field " + unit,
            {},
            shared,
            {}};
    for (double v : idx)
      p.xr.add(v);
    for (int k = 0; k < 3; ++k) {
      p.series.push_back({names[k], kAxisColour[k], idx, component(data, k), true});
    }
    draw_panel(o, p, 2 + side);
  }
  // Row 3 left: Z alone, where the tilt shows as a once-per-turn wave.
  {
    Panel p{col1,       row3,        pw, ph, "Z before and after (own scale)",
            time_label, "Z " + unit, {}, {}, {}};
    for (double v : idx)
      p.xr.add(v);
    Series b{"Z before", kBefore, idx, component(before, 2), true};
    Series a{"Z after", kAfter, idx, component(after, 2), true};
    for (const auto* s : {&b, &a}) {
      for (double v : s->y)
        p.yr.add(v);
    }
    p.series = {b, a};
    draw_panel(o, p, 4);
  }
  // Rows 4 and 5 are the seed paper's Figs. 3-5 for this swing: the components against the
  // carrier heading (from the compensated body x, y) before and after, the in-plane ellipse,
  // and the heading deviation curve with the out-of-plane residual.
  std::vector<double> heading;
  for (const auto& b : after) {
    double h = rad_to_deg(std::atan2(-b.y(), b.x()));
    heading.push_back(h < 0 ? h + 360.0 : h);
  }
  Range heading_axis;
  heading_axis.add(0.0);
  heading_axis.add(360.0);
  for (int side = 0; side < 2; ++side) {
    const auto& data = side == 0 ? before : after;
    Panel p{side == 0 ? col1 : col2,
            row4,
            pw,
            ph,
            side == 0 ? "Against heading, before (sensor frame)"
                      : "Against heading, after (body frame)",
            "heading (\u00b0)",
            "field " + unit,
            heading_axis,
            shared,
            {}};
    for (int k = 0; k < 3; ++k) {
      p.series.push_back({names[k], kAxisColour[k], heading, component(data, k), false});
    }
    draw_panel(o, p, 5 + side);
  }
  {
    // The body x-y trace (tilt removed) and the fitted ellipse of the in-plane iron.
    Panel p{col1, row5, pw, ph, "Body Y against X, ellipse", "X " + unit, "Y " + unit, {}, {}, {}};
    Series pts{"samples", kBefore, component(after, 0), component(after, 1)};
    for (double v : pts.x)
      p.xr.add(v);
    for (double v : pts.y)
      p.yr.add(v);
    p.series.push_back(pts);
    if (r.in_plane_iron) {
      const auto& iron = *r.in_plane_iron;
      Series ell{"ellipse", kAfter, {}, {}, true};
      const double c = std::cos(iron.major_axis_angle_rad),
                   sn = std::sin(iron.major_axis_angle_rad);
      for (int i = 0; i <= 180; ++i) {
        const double t = 2.0 * std::numbers::pi * i / 180.0;
        const double u = iron.semi_major * std::cos(t), v = iron.semi_minor * std::sin(t);
        ell.x.push_back(iron.hard_iron_body_xy.x() + c * u - sn * v);
        ell.y.push_back(iron.hard_iron_body_xy.y() + sn * u + c * v);
      }
      for (double v : ell.x)
        p.xr.add(v);
      for (double v : ell.y)
        p.yr.add(v);
      p.series.push_back(ell);
    }
    draw_panel(o, p, 7);
  }
  {
    // The deviation curve A + B sin h + ... (degrees) and the out-of-plane residual, scaled to
    // degrees of tilt (residual / R) so both share one axis.
    Panel p{col2,      row5,         pw, ph, "Deviation, residual", "heading (\u00b0)",
            "degrees", heading_axis, {}, {}};
    Series res{"residual/R", kBefore, heading, {}};
    const Eigen::Vector3d nrm = r.normal.normalized();
    for (const auto& m : before) {
      const double d = r.radius > 0 ? (nrm.dot(m) - r.plane_offset) / r.radius : 0.0;
      res.y.push_back(rad_to_deg(d));
    }
    for (double v : res.y)
      p.yr.add(v);
    p.series.push_back(res);
    if (r.deviation) {
      Series dev{"deviation", kAfter, {}, {}, true};
      for (int h = 0; h <= 360; h += 2) {
        dev.x.push_back(h);
        dev.y.push_back(deviation_at_deg(*r.deviation, h));
      }
      for (double v : dev.y)
        p.yr.add(v);
      p.series.push_back(dev);
    }
    draw_panel(o, p, 8);
  }
  // Row 3 right: the result table.
  {
    const double tx = col2 - 60, ty = table_top;
    o << "<text x=\"" << tx << "\" y=\"" << ty << "\" font-size=\"16\" font-weight=\"bold\" "
      << kFont << ">Result</text>\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double y = ty + 28 + rh * static_cast<double>(i);
      if (i % 2 == 0) {
        o << "<rect x=\"" << tx - 6 << "\" y=\"" << y - 17 << "\" width=\"640\" height=\"" << rh
          << "\" fill=\"#eef2f7\"/>\n";
      }
      const bool verdict = rows[i].first == "quality";
      const char* colour = !verdict                     ? "#000"
                           : r.quality == Quality::good ? "#1a7f37"
                           : r.quality == Quality::poor ? "#b35900"
                                                        : "#c62828";
      o << "<text x=\"" << tx << "\" y=\"" << y << "\" font-size=\"14\" " << kFont << ">"
        << xml_escape(rows[i].first) << "</text>\n";
      o << "<text x=\"" << tx + 200 << "\" y=\"" << y << "\" font-size=\"14\" fill=\"" << colour
        << "\"" << (verdict ? " font-weight=\"bold\"" : "") << " " << kFont << ">"
        << xml_escape(rows[i].second) << "</text>\n";
    }
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace cgw::calib::cli
