// Fuzzes the serial line framer (gateway/serial/line_framer.hpp) with arbitrary byte streams fed
// in arbitrary chunks, against its documented rules, and parses every line it delivers with
// every protocol, as the serial reader does (framer -> parse_line -> heading source lock).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "gateway/serial/heading_source.hpp"
#include "gateway/serial/line_framer.hpp"
#include "gateway/serial/protocol.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/serial_checks.hpp"

namespace {

using cgw::serial::LineFramer;

// What the framer reports, in order: a line, or an over-long line (empty text).
struct Event {
  bool overflow = false;
  std::string line;
  friend bool operator==(const Event&, const Event&) = default;
};

bool is_terminator(char c) noexcept {
  return c == '\r' || c == '\n';
}

// The rules of line_framer.hpp, stated on whole segments: the input split at every CR/LF, empty
// segments skipped; a terminated segment up to the cap is a line, a longer one (terminated or
// not) one overflow; an unterminated tail up to the cap stays pending.
struct Expected {
  std::vector<Event> events;
  std::size_t pending = 0;
  bool discarding = false;
};

Expected expected_events(std::string_view bytes, std::size_t cap) {
  Expected out;
  std::size_t start = 0;
  while (start <= bytes.size()) {
    std::size_t end = start;
    while (end < bytes.size() && !is_terminator(bytes[end]))
      ++end;
    const std::string_view segment = bytes.substr(start, end - start);
    const bool terminated = end < bytes.size();
    if (segment.size() > cap) {
      out.events.push_back({true, {}});
      if (!terminated) out.discarding = true;
    } else if (!segment.empty()) {
      if (terminated) {
        out.events.push_back({false, std::string(segment)});
      } else {
        out.pending = segment.size();
      }
    }
    start = end + 1;
  }
  return out;
}

// Deterministic chunk sizes from the input itself (libFuzzer needs a run to be repeatable).
std::vector<std::size_t> chunk_sizes(std::span<const std::uint8_t> data) {
  std::uint32_t state = 2166136261u;
  for (const std::uint8_t b : data)
    state = (state ^ b) * 16777619u;
  std::vector<std::size_t> sizes;
  std::size_t total = 0;
  while (total < data.size()) {
    state = state * 1664525u + 1013904223u;
    // Mostly short reads (a serial port hands over a few bytes at a time), sometimes long ones.
    const std::size_t n = (state >> 28) < 12 ? 1 + (state >> 16) % 16 : 1 + (state >> 8) % 600;
    sizes.push_back(n);
    total += n;
  }
  return sizes;
}

void parse_with_every_protocol(std::string_view line, cgw::serial::HeadingSourceLock& lock) {
  using namespace cgw::serial;
  for (const Protocol p :
       {Protocol::hmr3300, Protocol::hmr3000, Protocol::os5000, Protocol::nmea}) {
    ParserConfig config;
    config.protocol = p;
    const ParseResult r = parse_line(config, line, Clock::time_point{});
    cgw::fuzz::check_parse_result(r);
    if (const auto* s = std::get_if<CompassSample>(&r)) (void)lock.admit(*s);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = cgw::fuzz::as_text(data, size);
  const std::span<const char> all(bytes.data(), bytes.size());

  // Out-of-range caps are configuration errors, refused at construction.
  for (const std::size_t bad : {std::size_t{0}, cgw::serial::kMaxLineLength + 1}) {
    bool refused = false;
    try {
      LineFramer framer(bad);
    } catch (const std::invalid_argument&) {
      refused = true;
    }
    CGW_FUZZ_CHECK(refused);
  }

  const std::vector<std::size_t> chunks = chunk_sizes({data, size});
  cgw::serial::HeadingSourceLock lock;
  for (const std::size_t cap : {std::size_t{1}, std::size_t{7}, std::size_t{80},
                                cgw::serial::kDefaultMaxLineLength, cgw::serial::kMaxLineLength}) {
    const Expected expected = expected_events(bytes, cap);
    LineFramer framer(cap);
    std::vector<Event> got;
    std::size_t at = 0;
    for (const std::size_t n : chunks) {
      const std::size_t take = std::min(n, all.size() - at);
      framer.feed(
          all.subspan(at, take),
          [&](std::string_view line) {
            CGW_FUZZ_CHECK(!line.empty() && line.size() <= cap);
            CGW_FUZZ_CHECK(line.find_first_of("\r\n") == std::string_view::npos);
            got.push_back({false, std::string(line)});
          },
          [&] {
            got.push_back({true, {}});
          });
      at += take;
      CGW_FUZZ_CHECK(framer.pending() <= cap);
    }
    CGW_FUZZ_CHECK(got == expected.events);
    CGW_FUZZ_CHECK(framer.pending() == expected.pending);
    CGW_FUZZ_CHECK(framer.discarding() == expected.discarding);
    // The reader parses each line as the framer hands it over; once is enough for that.
    if (cap == cgw::serial::kDefaultMaxLineLength) {
      for (const Event& e : got) {
        if (!e.overflow) parse_with_every_protocol(e.line, lock);
      }
    }
    framer.reset();
    CGW_FUZZ_CHECK(framer.pending() == 0 && !framer.discarding());
  }
  return 0;
}
