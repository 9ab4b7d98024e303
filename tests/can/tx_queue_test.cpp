// The send queue policy: latest periodic value wins, must-deliver frames are never dropped
// silently, eviction order when full.
#include "can/tx_queue.hpp"

#include <gtest/gtest.h>

#include "tests/can/test_frames.hpp"

namespace {

using namespace cgw::can;

using test::frame;

TEST(TxQueue, PeriodicFrameReplacesItsStalePredecessorInPlace) {
  TxQueue q(8);
  EXPECT_EQ(q.push(frame(0x500, 1), TxClass::periodic), PushResult::queued);
  EXPECT_EQ(q.push(frame(0x510, 1), TxClass::periodic), PushResult::queued);
  EXPECT_EQ(q.push(frame(0x500, 2), TxClass::periodic), PushResult::replaced);
  EXPECT_EQ(q.push(frame(0x500, 3), TxClass::periodic), PushResult::replaced);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q.front().frame.can_id, 0x500u);  // kept its place in line
  EXPECT_EQ(q.front().frame.data[0], 3);      // with the latest value
  EXPECT_EQ(q.counters().replaced, 2u);
}

// A multiplexed message's pages (multiplexor in bits 0..3 of byte 0) are different data: a
// page replaces only its own stale predecessor, whatever its other bits say.
TEST(TxQueue, PagedFramesReplaceOnlyTheirOwnPage) {
  TxQueue q(8);
  EXPECT_EQ(q.push(frame(0x5A0, 0x20), TxClass::periodic_paged), PushResult::queued);  // page 0
  EXPECT_EQ(q.push(frame(0x5A0, 0x01), TxClass::periodic_paged), PushResult::queued);  // page 1
  EXPECT_EQ(q.push(frame(0x5A0, 0x02), TxClass::periodic_paged), PushResult::queued);  // page 2
  EXPECT_EQ(q.push(frame(0x5A0, 0xF2), TxClass::periodic_paged), PushResult::replaced);
  EXPECT_EQ(q.push(frame(0x5A0, 0x10), TxClass::periodic_paged), PushResult::replaced);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q.front().frame.data[0], 0x10);  // page 0, the latest value, in its place
  // Nor does a plain periodic frame of the same ID replace a page (or the reverse).
  EXPECT_EQ(q.push(frame(0x5A0, 0x00), TxClass::periodic), PushResult::queued);
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(q.counters().replaced, 2u);
}

TEST(TxQueue, MustDeliverFramesAreNeverMerged) {
  TxQueue q(8);
  q.push(frame(0x540, 1), TxClass::must_deliver);
  q.push(frame(0x540, 2), TxClass::must_deliver);
  q.push(frame(0x540, 3), TxClass::periodic);  // not merged into a must-deliver frame either
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q.counters().replaced, 0u);
  q.pop_front();
  EXPECT_EQ(q.front().frame.data[0], 2);
}

TEST(TxQueue, FullQueueEvictsTheOldestPeriodicFrame) {
  TxQueue q(3);
  q.push(frame(0x540, 1), TxClass::must_deliver);
  q.push(frame(0x500, 1), TxClass::periodic);
  q.push(frame(0x510, 1), TxClass::periodic);
  EXPECT_EQ(q.push(frame(0x560, 1), TxClass::must_deliver), PushResult::queued_after_eviction);
  EXPECT_EQ(q.counters().evicted, 1u);
  // Order now: ack 0x540, 0x510, result 0x560.
  EXPECT_EQ(q.front().frame.can_id, 0x540u);
  q.pop_front();
  EXPECT_EQ(q.front().frame.can_id, 0x510u);
}

TEST(TxQueue, FullOfMustDeliverFramesRefusesAndCounts) {
  TxQueue q(2);
  q.push(frame(0x540, 1), TxClass::must_deliver);
  q.push(frame(0x540, 2), TxClass::must_deliver);
  EXPECT_EQ(q.push(frame(0x540, 3), TxClass::must_deliver), PushResult::refused);
  EXPECT_EQ(q.push(frame(0x500, 3), TxClass::periodic), PushResult::refused);
  EXPECT_EQ(q.counters().refused_must_deliver, 1u);
  EXPECT_EQ(q.counters().refused_periodic, 1u);
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(q.front().frame.data[0], 1);  // nothing queued was touched
}

TEST(TxQueue, ReplacementWorksEvenWhenFull) {
  TxQueue q(2);
  q.push(frame(0x500, 1), TxClass::periodic);
  q.push(frame(0x540, 1), TxClass::must_deliver);
  EXPECT_EQ(q.push(frame(0x500, 9), TxClass::periodic), PushResult::replaced);
  EXPECT_EQ(q.counters().evicted, 0u);
  EXPECT_EQ(q.front().frame.data[0], 9);
}

}  // namespace
