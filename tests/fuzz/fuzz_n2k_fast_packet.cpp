// Fuzzes NMEA 2000 fast-packet reassembly (can/nmea2000/fast_packet_assembler.hpp) with arbitrary
// frame sequences and timing, and the decoders of reassembled packets (126464 PGN List, 126996
// Product Information) as the gateway and compass-decode --profile nmea2000 use them.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "can/nmea2000/fast_packet.hpp"
#include "can/nmea2000/fast_packet_assembler.hpp"
#include "can/nmea2000/n2k_id.hpp"
#include "can/nmea2000/pgn_list.hpp"
#include "can/nmea2000/product_information.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/compass-decode/n2k_frame_text.hpp"

namespace {

using namespace cgw::can;
using namespace cgw::can::n2k;
using Clock = FastPacketAssembler::Clock;

bool same_payload(const N2kPayload& a, const N2kPayload& b) {
  return a.size == b.size && std::equal(a.bytes.begin(), a.bytes.begin() + a.size, b.bytes.begin());
}

// A completed packet: its size is what the first frame announced (1..223), it took the frames
// that size needs, and encoding it again gives frames that reassemble to the same bytes.
void check_completed(const FastPacketMessage& m) {
  CGW_FUZZ_CHECK(m.payload.size >= 1 && m.payload.size <= kMaxFastPacketPayload);
  CGW_FUZZ_CHECK(m.frames == fast_packet_frame_count(m.payload.size));
  CGW_FUZZ_CHECK(m.sequence < 8);

  const FastPacketFrames frames = encode_fast_packet(m.id, m.payload.view(), m.sequence);
  CGW_FUZZ_CHECK(frames.count == m.frames);
  FastPacketAssembler again;
  std::optional<FastPacketMessage> done;
  for (std::size_t i = 0; i < frames.count; ++i) {
    CGW_FUZZ_CHECK(!done);
    done = again.push(m.id, frames.frames[i], Clock::time_point{});
  }
  CGW_FUZZ_CHECK(done && same_payload(done->payload, m.payload) && done->sequence == m.sequence);

  // The packets' decoders, on the PGN's own packets and on any payload.
  (void)decode_pgn_list(m);
  (void)decode_product_information(m);
  if (const auto list = decode_pgn_list(m.payload.view())) {
    CGW_FUZZ_CHECK(list->count <= PgnList::kMaxEntries);
    CGW_FUZZ_CHECK(decode_pgn_list(to_payload(*list).view()) == list);
  }
  if (const auto info = decode_product_information(m.payload.view())) {
    CGW_FUZZ_CHECK(to_payload(*info).size == ProductInformation::kPayloadSize);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FastPacketAssembler assembler;
  N2kFrameText text{N2kDecodeOptions{}};
  Clock::time_point now{};
  std::uint64_t completed = 0;
  cgw::fuzz::for_each_frame(data, size, [&](const cgw::fuzz::FrameRecord& r) {
    now += r.advance;
    const auto id = parse_can_id(r.frame.can_id);
    if (id) {
      if (const auto m = assembler.push(*id, r.frame, now)) {
        ++completed;
        check_completed(*m);
      }
      CGW_FUZZ_CHECK(assembler.in_progress() <= FastPacketAssembler::kMaxConcurrent);
      CGW_FUZZ_CHECK(assembler.counters().completed == completed);
    }
    // compass-decode's view of the same stream, with candump -L timestamps.
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "%.6f",
                  std::chrono::duration<double>(now.time_since_epoch()).count());
    (void)text.describe_record(
        CandumpRecord{.timestamp = stamp, .interface = "can0", .frame = r.frame, .fd = false});
  });
  return 0;
}
