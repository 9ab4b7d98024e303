// Fuzzes the candump text parser (can/candump_format.hpp, -L and default format) line by line, as
// compass-decode reads a log, decoding each frame with all three of its profiles (native,
// nmea2000, j1939); a classic frame must survive format_log_frame -> parse unchanged.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "can/candump_format.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/compass-decode/frame_text.hpp"
#include "tools/compass-decode/j1939_frame_text.hpp"
#include "tools/compass-decode/n2k_frame_text.hpp"

namespace {

using namespace cgw::can;

bool same_frame(const can_frame& a, const can_frame& b) {
  if (a.can_id != b.can_id || a.len != b.len) return false;
  if ((a.can_id & CAN_RTR_FLAG) != 0) return true;  // a remote frame has a length, no data
  for (std::size_t i = 0; i < a.len && i < CAN_MAX_DLEN; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

void check_record(const CandumpRecord& r) {
  CGW_FUZZ_CHECK(!r.interface.empty());
  CGW_FUZZ_CHECK(r.direction == 0 || r.direction == 'R' || r.direction == 'T');
  CGW_FUZZ_CHECK(r.frame.len <= (r.fd ? 64 : CAN_MAX_DLEN));
  if (r.fd) return;  // format_log_frame writes classic frames only
  const std::string text = "(0.000000) can0 " + format_log_frame(r.frame);
  const CandumpParse again = parse_candump_line(text);
  CGW_FUZZ_CHECK(again.kind == CandumpLineKind::frame);
  CGW_FUZZ_CHECK(same_frame(again.record.frame, r.frame));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = cgw::fuzz::as_text(data, size);
  // One decoder object per input stream, as compass-decode keeps one per file.
  N2kFrameText n2k{N2kDecodeOptions{}};
  J1939FrameText j1939{J1939DecodeOptions{}};
  std::size_t start = 0;
  while (start <= input.size()) {
    const std::size_t end = std::min(input.find('\n', start), input.size());
    const CandumpParse p = parse_candump_line(input.substr(start, end - start));
    if (p.kind == CandumpLineKind::frame) {
      check_record(p.record);
      (void)describe_record(p.record, DecodeOptions{});
      (void)describe_record(p.record, DecodeOptions{default_scheme(true, 0), true});
      (void)n2k.describe_record(p.record);
      (void)j1939.describe_record(p.record);
    }
    start = end + 1;
  }
  return 0;
}
