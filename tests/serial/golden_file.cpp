#include "tests/serial/golden_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <variant>

#include <gtest/gtest.h>

#include "tests/support/test_paths.hpp"

namespace cgw::serial::test {
namespace {

std::string data_path(const std::string& name) {
  return cgw::test::source_dir() + "/tests/data/serial/" + name;
}

std::vector<std::string> split(std::string_view text, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(sep, start);
    out.emplace_back(text.substr(start, at - start));
    if (at == std::string_view::npos) return out;
    start = at + 1;
  }
}

bool to_bool(const std::string& v) {
  return v == "true" || v == "1";
}

ParserConfig apply_options(Protocol protocol, const std::string& text) {
  ParserConfig c;
  c.protocol = protocol;
  std::istringstream in(text);
  std::string kv;
  while (in >> kv) {
    const std::size_t eq = kv.find('=');
    const std::string k = kv.substr(0, eq);
    const std::string v = eq == std::string::npos ? "" : kv.substr(eq + 1);
    if (k == "tilt_order") {
      c.hmr3300.tilt_order = v == "roll_pitch" ? TiltOrder::roll_pitch : TiltOrder::pitch_roll;
    } else if (k == "uT_per_count") {
      c.hmr3300.field_uT_per_count = std::stod(v);
    } else if (k == "require_checksum") {
      c.nmea.require_checksum = c.os5000.require_checksum = to_bool(v);
    } else if (k == "uT_per_unit") {
      c.nmea.xdr_field_uT_per_unit = c.os5000.field_uT_per_unit = std::stod(v);
    } else if (k == "ccd_uT_per_unit") {
      c.nmea.ccd_field_uT_per_unit = std::stod(v);
    } else if (k == "angle_unit") {
      c.nmea.hmr3000_angle_unit = v == "mils" ? AngleUnit::mils : AngleUnit::degrees;
    } else {
      throw std::invalid_argument("unknown option " + k);
    }
  }
  return c;
}

std::optional<Eigen::Vector3d> vector_of(const std::string& v) {
  const auto parts = split(v, ',');
  if (parts.size() != 3) return std::nullopt;
  return Eigen::Vector3d(std::stod(parts[0]), std::stod(parts[1]), std::stod(parts[2]));
}

std::string status_text(DeviceStatus s) {
  static const std::array<std::pair<DeviceStatus, const char*>, 8> names{{
      {DeviceStatus::heading_alarm, "heading_alarm"},
      {DeviceStatus::pitch_alarm, "pitch_alarm"},
      {DeviceStatus::roll_alarm, "roll_alarm"},
      {DeviceStatus::field_saturated, "field_saturated"},
      {DeviceStatus::field_warning, "field_warning"},
      {DeviceStatus::tilt_warning, "tilt_warning"},
      {DeviceStatus::calibrating, "calibrating"},
      {DeviceStatus::field_implausible, "field_implausible"},
  }};
  std::string out;
  for (const auto& [flag, name] : names) {
    if (has(s, flag)) out += (out.empty() ? "" : "|") + std::string(name);
  }
  return out.empty() ? "none" : out;
}

void expect_number(const char* key, const std::optional<double>& got,
                   const std::map<std::string, std::string>& want) {
  const auto it = want.find(key);
  if (it == want.end()) {
    EXPECT_FALSE(got.has_value()) << key << " should be absent, is " << got.value_or(0.0);
    return;
  }
  ASSERT_TRUE(got.has_value()) << key << " missing";
  EXPECT_NEAR(*got, std::stod(it->second), 1e-9) << key;
}

void expect_vector(const char* key, const std::optional<Eigen::Vector3d>& got,
                   const std::map<std::string, std::string>& want) {
  const auto it = want.find(key);
  if (it == want.end()) {
    EXPECT_FALSE(got.has_value()) << key << " should be absent";
    return;
  }
  ASSERT_TRUE(got.has_value()) << key << " missing";
  const auto v = vector_of(it->second);
  ASSERT_TRUE(v.has_value()) << "bad expectation " << it->second;
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_NEAR((*got)[i], (*v)[i], 1e-8) << key << "[" << i << "]";
  }
}

}  // namespace

std::string unescape(std::string_view t) {
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != '\\' || i + 1 == t.size()) {
      out.push_back(t[i]);
      continue;
    }
    const char e = t[++i];
    if (e == 'x' && i + 2 < t.size()) {
      out.push_back(static_cast<char>(std::stoi(std::string(t.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else if (e == 't') {
      out.push_back('\t');
    } else if (e == 'r') {
      out.push_back('\r');
    } else if (e == 'n') {
      out.push_back('\n');
    } else if (e == 'R') {  // \R{N,c}
      const std::size_t close = t.find('}', i);
      const std::string inner(t.substr(i + 2, close - i - 2));
      const std::size_t comma = inner.rfind(',');
      out.append(std::stoul(inner.substr(0, comma)), inner.at(comma + 1));
      i = close;
    } else {
      out.push_back(e);
    }
  }
  return out;
}

std::vector<GoldenCase> load_golden(const std::string& name) {
  std::ifstream in(data_path(name));
  if (!in) return {GoldenCase{name, 0, {}, {}, {}, "cannot read " + data_path(name)}};
  std::vector<GoldenCase> cases;
  Protocol protocol = Protocol::hmr3300;
  ParserConfig config;
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    if (raw.empty() || (raw[0] == '#' && raw.find('\t') == std::string::npos)) continue;
    if (raw.rfind("@protocol ", 0) == 0) {
      protocol = protocol_from_name(raw.substr(10)).value();
      config = apply_options(protocol, "");
      continue;
    }
    if (raw.rfind("@options", 0) == 0) {
      config = apply_options(protocol, raw.substr(8));
      continue;
    }
    const std::size_t tab = raw.find('\t');
    if (tab == std::string::npos) {
      return {GoldenCase{name, line_no, raw, {}, {}, "no TAB on line " + std::to_string(line_no)}};
    }
    cases.push_back({name, line_no, unescape(raw.substr(0, tab)), raw.substr(tab + 1), config, {}});
  }
  return cases;
}

std::vector<HostileCase> load_hostile() {
  std::ifstream in(data_path("hostile_lines.tsv"));
  if (!in) return {HostileCase{"load", 0, {}, {}, "cannot read hostile_lines.tsv"}};
  std::vector<HostileCase> cases;
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    if (raw.empty() || raw[0] == '#') continue;
    const auto cols = split(raw, '\t');
    if (cols.size() != 6) {
      return {HostileCase{
          "load", line_no, {}, {}, "want 6 columns on line " + std::to_string(line_no)}};
    }
    HostileCase c{cols[0], line_no, {}, unescape(cols[5]), {}};
    const Protocol order[] = {Protocol::hmr3300, Protocol::hmr3000, Protocol::nmea,
                              Protocol::os5000};
    for (std::size_t i = 0; i < 4; ++i)
      c.reasons[static_cast<std::size_t>(order[i])] = cols[i + 1];
    cases.push_back(std::move(c));
  }
  return cases;
}

std::string describe(const ParseResult& r) {
  std::ostringstream o;
  if (const auto* s = std::get_if<CompassSample>(&r)) {
    o << "sample";
    if (s->heading_sensor_deg) {
      o << " heading=" << *s->heading_sensor_deg
        << (s->heading_reference == HeadingReference::true_north ? "(true)" : "");
    }
    if (s->pitch_sensor_deg) o << " pitch=" << *s->pitch_sensor_deg;
    if (s->roll_sensor_deg) o << " roll=" << *s->roll_sensor_deg;
    if (s->field_sensor_uT) o << " field_uT=" << s->field_sensor_uT->transpose();
    if (s->accel_sensor_g) o << " accel_g=" << s->accel_sensor_g->transpose();
    if (s->status != DeviceStatus::none) o << " status=" << status_text(s->status);
    if (!s->source.empty()) o << " source=" << s->source.view();
  } else if (const auto* j = std::get_if<Rejection>(&r)) {
    o << "reject=" << to_string(j->reason);
  } else {
    o << "message=" << to_string(std::get<DeviceMessage>(r).kind);
  }
  return o.str();
}

void check_expectation(const ParseResult& result, std::string_view expectation) {
  std::map<std::string, std::string> want;
  std::istringstream in{std::string(expectation)};
  std::string kv;
  while (in >> kv) {
    const std::size_t eq = kv.find('=');
    want[kv.substr(0, eq)] = eq == std::string::npos ? "" : kv.substr(eq + 1);
  }
  SCOPED_TRACE("got: " + describe(result));
  if (const auto it = want.find("reject"); it != want.end()) {
    const auto* j = std::get_if<Rejection>(&result);
    ASSERT_NE(j, nullptr) << "expected a rejection";
    EXPECT_EQ(to_string(j->reason), it->second);
    return;
  }
  if (const auto it = want.find("message"); it != want.end()) {
    const auto* m = std::get_if<DeviceMessage>(&result);
    ASSERT_NE(m, nullptr) << "expected a device message";
    EXPECT_EQ(to_string(m->kind), it->second);
    return;
  }
  const auto* s = std::get_if<CompassSample>(&result);
  ASSERT_NE(s, nullptr) << "expected a sample";
  expect_number("heading", s->heading_sensor_deg, want);
  expect_number("pitch", s->pitch_sensor_deg, want);
  expect_number("roll", s->roll_sensor_deg, want);
  expect_number("temperature", s->temperature_degC, want);
  expect_number("deviation", s->deviation_east_deg, want);
  expect_number("variation", s->variation_east_deg, want);
  expect_vector("field_uT", s->field_sensor_uT, want);
  expect_vector("accel_g", s->accel_sensor_g, want);
  const std::string ref = want.count("ref") ? want["ref"] : "magnetic";
  EXPECT_EQ(s->heading_reference == HeadingReference::true_north ? "true" : "magnetic", ref);
  EXPECT_EQ(status_text(s->status), want.count("status") ? want["status"] : "none");
  // The sentence address, checked where the expectation names it.
  if (const auto it = want.find("source"); it != want.end()) {
    EXPECT_EQ(s->source.view(), it->second);
  }
  for (const auto& [k, v] : want) {
    static const std::array<std::string_view, 12> known{
        "heading",  "pitch",   "roll", "temperature", "deviation", "variation",
        "field_uT", "accel_g", "ref",  "status",      "reject",    "source"};
    EXPECT_NE(std::find(known.begin(), known.end(), k), known.end()) << "unknown key " << k;
  }
}

void PrintTo(const GoldenCase& c, std::ostream* os) {
  *os << c.file << ":" << c.line_no << " '" << c.line << "' -> " << c.expectation;
}

void PrintTo(const HostileCase& c, std::ostream* os) {
  *os << "hostile_lines.tsv:" << c.line_no << " " << c.name << " (" << c.line.size() << " bytes)";
}

std::string case_name(const GoldenCase& c) {
  std::string stem = c.file.substr(0, c.file.find('.'));
  return stem + "_line" + std::to_string(c.line_no);
}

}  // namespace cgw::serial::test
