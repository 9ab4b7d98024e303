// Fast packets: the frame layout, the sequence counter, and reassembly with lost, reordered,
// interleaved and late frames.
#include "can/nmea2000/fast_packet.hpp"

#include <chrono>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "can/nmea2000/fast_packet_assembler.hpp"

namespace {

using namespace cgw::can::n2k;
using namespace std::chrono_literals;
using Clock = FastPacketAssembler::Clock;

const N2kId kProduct{.priority = 6, .pgn = 126996, .source = 0x23};

std::vector<std::uint8_t> bytes(std::size_t n, std::uint8_t first = 0) {
  std::vector<std::uint8_t> v(n);
  std::iota(v.begin(), v.end(), first);
  return v;
}

TEST(N2kFastPacket, FrameCount) {
  EXPECT_EQ(fast_packet_frame_count(0), 1u);
  EXPECT_EQ(fast_packet_frame_count(6), 1u);
  EXPECT_EQ(fast_packet_frame_count(7), 2u);
  EXPECT_EQ(fast_packet_frame_count(13), 2u);
  EXPECT_EQ(fast_packet_frame_count(14), 3u);
  EXPECT_EQ(fast_packet_frame_count(134), 20u);
  EXPECT_EQ(fast_packet_frame_count(223), 32u);
  EXPECT_EQ(fast_packet_frame_count(224), 0u);
}

TEST(N2kFastPacket, LayoutOfEveryFrame) {
  const auto payload = bytes(20, 0x10);
  const FastPacketFrames out = encode_fast_packet(kProduct, payload, 5);
  ASSERT_EQ(out.count, 3u);
  for (const can_frame& f : out.view()) {
    EXPECT_EQ(f.can_id, 0x19F01423u | CAN_EFF_FLAG);
    EXPECT_EQ(f.len, 8);
  }
  // frame 0: seq 5 << 5 | 0, total length, payload 0..5
  EXPECT_EQ(out.frames[0].data[0], 0xA0);
  EXPECT_EQ(out.frames[0].data[1], 20);
  EXPECT_EQ(out.frames[0].data[2], 0x10);
  EXPECT_EQ(out.frames[0].data[7], 0x15);
  // frame 1: seq | 1, payload 6..12
  EXPECT_EQ(out.frames[1].data[0], 0xA1);
  EXPECT_EQ(out.frames[1].data[1], 0x16);
  EXPECT_EQ(out.frames[1].data[7], 0x1C);
  // frame 2: seq | 2, payload 13..19, then 0xFF padding (none here: 7 bytes exactly)
  EXPECT_EQ(out.frames[2].data[0], 0xA2);
  EXPECT_EQ(out.frames[2].data[7], 0x23);

  const FastPacketFrames padded = encode_fast_packet(kProduct, bytes(8), 7);
  ASSERT_EQ(padded.count, 2u);
  EXPECT_EQ(padded.frames[1].data[0], 0xE1);
  EXPECT_EQ(padded.frames[1].data[1], 6);
  EXPECT_EQ(padded.frames[1].data[2], 7);
  for (int i = 3; i < 8; ++i)
    EXPECT_EQ(padded.frames[1].data[i], 0xFF) << i;
}

TEST(N2kFastPacket, TooLongGivesNoFrames) {
  EXPECT_EQ(encode_fast_packet(kProduct, bytes(224), 0).count, 0u);
  const FastPacketFrames most = encode_fast_packet(kProduct, bytes(223), 0);
  EXPECT_EQ(most.count, 32u);
  EXPECT_EQ(most.frames[31].data[0], 31);
}

TEST(N2kFastPacket, EncoderCountsPerPgnAndWraps) {
  FastPacketEncoder enc;
  const auto p = bytes(10);
  const N2kId list{.priority = 6, .pgn = 126464, .source = 0x23};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(enc.encode(kProduct, p).frames[0].data[0] >> 5, i);
  }
  EXPECT_EQ(enc.encode(kProduct, p).frames[0].data[0] >> 5, 0);  // 7 -> 0
  EXPECT_EQ(enc.encode(list, p).frames[0].data[0] >> 5, 0);      // its own counter
  EXPECT_EQ(enc.next_sequence(126996), 1);
  enc.set_next_sequence(126464, 6);
  EXPECT_EQ(enc.encode(list, p).frames[0].data[0] >> 5, 6);
  EXPECT_EQ(enc.encode(list, p).frames[0].data[0] >> 5, 7);
  EXPECT_EQ(enc.encode(list, p).frames[0].data[0] >> 5, 0);
}

TEST(N2kFastPacket, EncoderBeyondItsPgnCapacityStillCounts) {
  FastPacketEncoder enc;
  for (std::uint32_t i = 0; i < FastPacketEncoder::kMaxPgns + 3; ++i) {
    const N2kId id{.priority = 6, .pgn = 130000 + i, .source = 1};
    const auto a = enc.encode(id, bytes(3)).frames[0].data[0] >> 5;
    const auto b = enc.encode(id, bytes(3)).frames[0].data[0] >> 5;
    EXPECT_NE(a, b) << i;
  }
}

struct Feed {
  FastPacketAssembler a;
  Clock::time_point t{};
  std::optional<FastPacketMessage> push(const N2kId& id, const can_frame& f,
                                        std::chrono::milliseconds gap = 1ms) {
    t += gap;
    return a.push(id, f, t);
  }
};

TEST(N2kFastPacket, ReassemblesInOrder) {
  const auto payload = bytes(134, 1);
  const FastPacketFrames out = encode_fast_packet(kProduct, payload, 3);
  Feed feed;
  for (std::size_t i = 0; i + 1 < out.count; ++i)
    EXPECT_FALSE(feed.push(kProduct, out.frames[i]));
  EXPECT_EQ(feed.a.in_progress(), 1u);
  const auto done = feed.push(kProduct, out.frames[out.count - 1]);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->id, kProduct);
  EXPECT_EQ(done->sequence, 3);
  EXPECT_EQ(done->frames, 20u);
  ASSERT_EQ(done->payload.size, 134u);
  EXPECT_TRUE(std::equal(payload.begin(), payload.end(), done->payload.bytes.begin()));
  EXPECT_EQ(feed.a.counters().completed, 1u);
  EXPECT_EQ(feed.a.in_progress(), 0u);
}

TEST(N2kFastPacket, SingleFramePacketCompletesAtOnce) {
  const FastPacketFrames out = encode_fast_packet(kProduct, bytes(4, 9), 2);
  Feed feed;
  const auto done = feed.push(kProduct, out.frames[0]);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->payload.size, 4u);
  EXPECT_EQ(done->payload.bytes[3], 12);
}

TEST(N2kFastPacket, LostFrameDropsThePartialPacket) {
  const FastPacketFrames out = encode_fast_packet(kProduct, bytes(30), 1);
  Feed feed;
  feed.push(kProduct, out.frames[0]);
  feed.push(kProduct, out.frames[1]);
  EXPECT_FALSE(feed.push(kProduct, out.frames[3]));  // frame 2 lost
  EXPECT_EQ(feed.a.counters().out_of_order, 1u);
  EXPECT_EQ(feed.a.in_progress(), 0u);
  EXPECT_FALSE(feed.push(kProduct, out.frames[4]));  // the rest has no packet to join
  EXPECT_EQ(feed.a.counters().without_start, 1u);
  EXPECT_EQ(feed.a.counters().completed, 0u);
  // The next packet goes through.
  const FastPacketFrames next = encode_fast_packet(kProduct, bytes(30), 2);
  std::optional<FastPacketMessage> done;
  for (const can_frame& f : next.view())
    done = feed.push(kProduct, f);
  EXPECT_TRUE(done);
}

TEST(N2kFastPacket, RepeatedFrameIsOutOfOrder) {
  const FastPacketFrames out = encode_fast_packet(kProduct, bytes(30), 1);
  Feed feed;
  feed.push(kProduct, out.frames[0]);
  feed.push(kProduct, out.frames[1]);
  EXPECT_FALSE(feed.push(kProduct, out.frames[1]));
  EXPECT_EQ(feed.a.counters().out_of_order, 1u);
}

TEST(N2kFastPacket, NewSequenceBeforeCompletionStartsOver) {
  const FastPacketFrames first = encode_fast_packet(kProduct, bytes(30), 4);
  const FastPacketFrames second = encode_fast_packet(kProduct, bytes(30, 100), 5);
  Feed feed;
  feed.push(kProduct, first.frames[0]);
  feed.push(kProduct, first.frames[1]);
  std::optional<FastPacketMessage> done;
  for (const can_frame& f : second.view())
    done = feed.push(kProduct, f);
  EXPECT_EQ(feed.a.counters().sequence_changed, 1u);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->sequence, 5);
  EXPECT_EQ(done->payload.bytes[0], 100);
}

TEST(N2kFastPacket, FrameOfAnotherSequenceMidPacketDropsIt) {
  const FastPacketFrames first = encode_fast_packet(kProduct, bytes(30), 4);
  const FastPacketFrames second = encode_fast_packet(kProduct, bytes(30), 5);
  Feed feed;
  feed.push(kProduct, first.frames[0]);
  EXPECT_FALSE(feed.push(kProduct, second.frames[1]));
  EXPECT_EQ(feed.a.counters().sequence_changed, 1u);
  EXPECT_EQ(feed.a.in_progress(), 0u);
}

TEST(N2kFastPacket, SequenceCounterWrapIsANewPacket) {
  // 7 then 0: consecutive packets of one PGN through the wrap.
  FastPacketEncoder enc;
  enc.set_next_sequence(kProduct.pgn, 7);
  Feed feed;
  for (int n = 0; n < 2; ++n) {
    const FastPacketFrames out = enc.encode(kProduct, bytes(20, static_cast<std::uint8_t>(n)));
    std::optional<FastPacketMessage> done;
    for (const can_frame& f : out.view())
      done = feed.push(kProduct, f);
    ASSERT_TRUE(done) << n;
    EXPECT_EQ(done->sequence, n == 0 ? 7 : 0);
    EXPECT_EQ(done->payload.bytes[0], n);
  }
  EXPECT_EQ(feed.a.counters().completed, 2u);
  EXPECT_EQ(feed.a.counters().sequence_changed, 0u);
}

TEST(N2kFastPacket, TwoSourcesInterleaved) {
  const N2kId other{.priority = 6, .pgn = 126996, .source = 0x42};
  const FastPacketFrames a = encode_fast_packet(kProduct, bytes(40, 0), 1);
  const FastPacketFrames b = encode_fast_packet(other, bytes(40, 50), 1);  // same sequence id
  Feed feed;
  std::vector<FastPacketMessage> done;
  for (std::size_t i = 0; i < a.count; ++i) {
    if (auto m = feed.push(kProduct, a.frames[i])) done.push_back(*m);
    if (auto m = feed.push(other, b.frames[i])) done.push_back(*m);
  }
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done[0].id.source, 0x23);
  EXPECT_EQ(done[0].payload.bytes[0], 0);
  EXPECT_EQ(done[1].id.source, 0x42);
  EXPECT_EQ(done[1].payload.bytes[0], 50);
  EXPECT_EQ(feed.a.counters().completed, 2u);
}

TEST(N2kFastPacket, TwoPgnsOfOneSourceInterleaved) {
  const N2kId list{.priority = 6, .pgn = 126464, .source = 0x23};
  const FastPacketFrames a = encode_fast_packet(kProduct, bytes(20), 0);
  const FastPacketFrames b = encode_fast_packet(list, bytes(20), 0);
  Feed feed;
  int done = 0;
  for (std::size_t i = 0; i < a.count; ++i) {
    done += feed.push(kProduct, a.frames[i]) ? 1 : 0;
    done += feed.push(list, b.frames[i]) ? 1 : 0;
  }
  EXPECT_EQ(done, 2);
}

TEST(N2kFastPacket, GapOverTheTimeoutDropsThePartialPacket) {
  const FastPacketFrames out = encode_fast_packet(kProduct, bytes(20), 1);
  Feed feed;
  feed.push(kProduct, out.frames[0]);
  feed.push(kProduct, out.frames[1], 750ms);  // exactly the limit: still fine
  EXPECT_EQ(feed.a.counters().timed_out, 0u);
  EXPECT_FALSE(feed.push(kProduct, out.frames[2], 751ms));
  EXPECT_EQ(feed.a.counters().timed_out, 1u);
  EXPECT_EQ(feed.a.counters().without_start, 1u);
  EXPECT_EQ(feed.a.counters().completed, 0u);
}

TEST(N2kFastPacket, StaleSlotsOfOtherSourcesExpire) {
  const FastPacketFrames out = encode_fast_packet(kProduct, bytes(20), 1);
  Feed feed;
  feed.push(kProduct, out.frames[0]);
  const N2kId other{.priority = 6, .pgn = 126996, .source = 0x42};
  feed.push(other, encode_fast_packet(other, bytes(2), 0).frames[0], 2s);
  EXPECT_EQ(feed.a.counters().timed_out, 1u);
  EXPECT_EQ(feed.a.in_progress(), 0u);
}

TEST(N2kFastPacket, BoundedConcurrencyEvictsTheOldest) {
  Feed feed;
  const std::size_t n = FastPacketAssembler::kMaxConcurrent + 1;
  std::vector<FastPacketFrames> packets;
  for (std::size_t s = 0; s < n; ++s) {
    const N2kId id{.priority = 6, .pgn = 126996, .source = static_cast<std::uint8_t>(s)};
    packets.push_back(encode_fast_packet(id, bytes(20), 0));
    feed.push(id, packets.back().frames[0]);
  }
  EXPECT_EQ(feed.a.counters().evicted, 1u);
  EXPECT_EQ(feed.a.in_progress(), FastPacketAssembler::kMaxConcurrent);
  // Source 0 was the oldest: its packet cannot complete; source 1's can.
  const N2kId s0{.priority = 6, .pgn = 126996, .source = 0};
  const N2kId s1{.priority = 6, .pgn = 126996, .source = 1};
  EXPECT_FALSE(feed.push(s0, packets[0].frames[1]));
  EXPECT_FALSE(feed.push(s0, packets[0].frames[2]));
  EXPECT_FALSE(feed.push(s1, packets[1].frames[1]));
  EXPECT_TRUE(feed.push(s1, packets[1].frames[2]));
}

TEST(N2kFastPacket, MalformedFirstFramesAreIgnored) {
  Feed feed;
  can_frame f{};
  f.can_id = to_can_id(kProduct);
  f.len = 8;
  f.data[0] = 0x20;
  f.data[1] = 0;  // length 0
  EXPECT_FALSE(feed.push(kProduct, f));
  f.data[1] = 224;  // longer than a fast packet can be
  EXPECT_FALSE(feed.push(kProduct, f));
  f.data[1] = 20;
  f.len = 5;  // too short for the 6 bytes it must carry
  EXPECT_FALSE(feed.push(kProduct, f));
  f.len = 0;
  EXPECT_FALSE(feed.push(kProduct, f));
  EXPECT_EQ(feed.a.counters().malformed, 4u);
  EXPECT_EQ(feed.a.in_progress(), 0u);
}

TEST(N2kFastPacket, ShortLastFrameIsAccepted) {
  // Some senders do not pad the last frame: its DLC covers just the bytes left.
  FastPacketFrames out = encode_fast_packet(kProduct, bytes(8), 1);
  out.frames[1].len = 3;
  Feed feed;
  feed.push(kProduct, out.frames[0]);
  const auto done = feed.push(kProduct, out.frames[1]);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->payload.size, 8u);
  EXPECT_EQ(done->payload.bytes[7], 7);
}

}  // namespace
