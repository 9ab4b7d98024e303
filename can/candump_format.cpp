#include "can/candump_format.hpp"

#include <array>
#include <cstdio>

namespace cgw::can {
namespace {

bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

int hex_digit(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_space(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_space(s.back()))
    s.remove_suffix(1);
  return s;
}

// Splits off the next whitespace-separated token.
std::string_view next_token(std::string_view& s) noexcept {
  while (!s.empty() && is_space(s.front()))
    s.remove_prefix(1);
  std::size_t n = 0;
  while (n < s.size() && !is_space(s[n]))
    ++n;
  const std::string_view t = s.substr(0, n);
  s.remove_prefix(n);
  return t;
}

std::optional<std::uint32_t> parse_hex(std::string_view s) noexcept {
  if (s.empty() || s.size() > 8) return std::nullopt;
  std::uint32_t v = 0;
  for (char c : s) {
    const int d = hex_digit(c);
    if (d < 0) return std::nullopt;
    v = (v << 4) | static_cast<std::uint32_t>(d);
  }
  return v;
}

// candump prints 3 digits for standard IDs and 8 for extended ones and error frames.
std::optional<canid_t> parse_id(std::string_view s) noexcept {
  const auto v = parse_hex(s);
  if (!v) return std::nullopt;
  if (s.size() == 3) {
    if (*v > CAN_SFF_MASK) return std::nullopt;
    return *v;
  }
  if (s.size() != 8) return std::nullopt;
  if ((*v & CAN_ERR_FLAG) != 0) return (*v & (CAN_ERR_MASK | CAN_ERR_FLAG));
  if (*v > CAN_EFF_MASK) return std::nullopt;
  return *v | CAN_EFF_FLAG;
}

// Hex byte pairs, optionally separated by '.', into `out` (at most `max` bytes).
std::optional<std::size_t> parse_bytes(std::string_view s, unsigned char* out,
                                       std::size_t max) noexcept {
  std::size_t n = 0;
  while (!s.empty()) {
    if (s.front() == '.') {
      s.remove_prefix(1);
      continue;
    }
    if (s.size() < 2 || n >= max) return std::nullopt;
    const int hi = hex_digit(s[0]);
    const int lo = hex_digit(s[1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out[n++] = static_cast<unsigned char>(hi * 16 + lo);
    s.remove_prefix(2);
  }
  return n;
}

bool parse_log_frame(std::string_view token, CandumpRecord& r) noexcept {
  const std::size_t hash = token.find('#');
  const auto id = parse_id(token.substr(0, hash));
  if (!id) return false;
  r.frame.can_id = *id;
  std::string_view data = token.substr(hash + 1);
  if (!data.empty() && data.front() == '#') {  // CAN FD: "##<flags><data>"
    if (data.size() < 2 || hex_digit(data[1]) < 0) return false;
    std::array<unsigned char, 64> fd{};
    const auto n = parse_bytes(data.substr(2), fd.data(), fd.size());
    if (!n) return false;
    r.fd = true;
    r.frame.len = static_cast<__u8>(*n);
    for (std::size_t i = 0; i < *n && i < CAN_MAX_DLEN; ++i)
      r.frame.data[i] = fd[i];
    return true;
  }
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    r.frame.can_id |= CAN_RTR_FLAG;
    r.frame.len = 0;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') {
      r.frame.len = static_cast<__u8>(data[1] - '0');
    } else if (data.size() != 1) {
      return false;
    }
    return true;
  }
  if (const std::size_t u = data.find('_'); u != std::string_view::npos) {
    data = data.substr(0, u);  // "_<dlc>": a raw DLC 9..15 of an 8-byte frame; the data is all
  }
  const auto n = parse_bytes(data, r.frame.data, CAN_MAX_DLEN);
  if (!n) return false;
  r.frame.len = static_cast<__u8>(*n);
  return true;
}

bool parse_default_frame(std::string_view rest, CandumpRecord& r) noexcept {
  std::string_view t = next_token(rest);
  if (t == "RX" || t == "TX") {  // -x: direction, BRS and ESI columns
    r.direction = t[0];
    next_token(rest);
    next_token(rest);
    t = next_token(rest);
  }
  const auto id = parse_id(t);
  if (!id) return false;
  r.frame.can_id = *id;
  const std::string_view len = next_token(rest);
  if (len.size() < 3 || len.front() != '[' || len.back() != ']') return false;
  const std::string_view digits = len.substr(1, len.size() - 2);
  unsigned n = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
    n = n * 10 + static_cast<unsigned>(c - '0');
  }
  r.fd = digits.size() == 2;  // candump prints an FD length with two digits: [08], [64]
  if (n > (r.fd ? 64u : 8u)) return false;
  std::string_view probe = rest;
  if (next_token(probe) == "remote" && next_token(probe) == "request") {
    r.frame.can_id |= CAN_RTR_FLAG;
    r.frame.len = static_cast<__u8>(n);
    return true;
  }
  r.frame.len = static_cast<__u8>(n);
  for (unsigned i = 0; i < n; ++i) {
    const std::string_view b = next_token(rest);
    unsigned char byte = 0;
    if (b.size() != 2 || !parse_bytes(b, &byte, 1)) return false;
    if (i < CAN_MAX_DLEN) r.frame.data[i] = byte;
  }
  return true;  // whatever follows (-a ASCII, -e "ERRORFRAME") is commentary
}

}  // namespace

CandumpParse parse_candump_line(std::string_view line) noexcept {
  CandumpParse p;
  std::string_view s = trim(line);
  if (s.empty() || s.front() == '#') {
    p.kind = CandumpLineKind::blank;
    return p;
  }
  CandumpRecord& r = p.record;
  if (s.front() == '(') {
    const std::size_t close = s.find(')');
    if (close == std::string_view::npos) return p;
    r.timestamp = s.substr(1, close - 1);
    s.remove_prefix(close + 1);
  }
  r.interface = next_token(s);
  if (r.interface.empty()) return p;
  std::string_view probe = s;
  const std::string_view first = next_token(probe);
  bool ok = false;
  if (first.find('#') != std::string_view::npos) {
    ok = parse_log_frame(first, r);
    const std::string_view dir = next_token(probe);
    if (dir == "R" || dir == "T") r.direction = dir[0];
    ok = ok && (dir.empty() || dir == "R" || dir == "T");
  } else {
    ok = parse_default_frame(s, r);
  }
  if (ok) p.kind = CandumpLineKind::frame;
  return p;
}

std::string format_log_frame(const can_frame& f) {
  char buf[64];
  int n = 0;
  if ((f.can_id & CAN_ERR_FLAG) != 0) {
    n = std::snprintf(buf, sizeof buf, "%08X#", f.can_id & (CAN_ERR_MASK | CAN_ERR_FLAG));
  } else if ((f.can_id & CAN_EFF_FLAG) != 0) {
    n = std::snprintf(buf, sizeof buf, "%08X#", f.can_id & CAN_EFF_MASK);
  } else {
    n = std::snprintf(buf, sizeof buf, "%03X#", f.can_id & CAN_SFF_MASK);
  }
  std::string out(buf, static_cast<std::size_t>(n));
  if ((f.can_id & CAN_RTR_FLAG) != 0) {
    out += 'R';
    if (f.len > 0) out += static_cast<char>('0' + (f.len > 8 ? 8 : f.len));
    return out;
  }
  for (std::size_t i = 0; i < f.len && i < CAN_MAX_DLEN; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    out += buf;
  }
  return out;
}

}  // namespace cgw::can
