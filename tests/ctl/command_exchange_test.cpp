// The command/ack/retry machine of compass-ctl, fed with frames and `now` by hand.
#include "tools/compass-ctl/command_exchange.hpp"

#include <cstring>

#include <gtest/gtest.h>

#include "can/messages.hpp"

namespace cgw::ctl {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace command_exchange_test {
namespace {

using can::CommandResult;
using can::Opcode;

can_frame ack(const can::IdScheme& ids, Opcode op, std::uint8_t seq, CommandResult r,
              std::uint8_t to = can::kDefaultToolAddress) {
  return can::encode(can::GatewayCommandAckMsg{op, seq, r}, ids, to);
}

TEST(CommandExchange, SendsTheCommandAndEndsOnItsAck) {
  const auto ids = can::default_scheme(false, 3);
  const auto profile = make_native_profile(ids);
  CommandExchange ex(*profile, can::kDefaultToolAddress);
  const can_frame f = ex.start(Opcode::start_calibration, 120, 17, 10.0);
  const auto cmd = can::decode_gateway_command(f, ids);
  ASSERT_EQ(cmd.status, can::CommandFrameStatus::ok);
  EXPECT_EQ(cmd.command.opcode, Opcode::start_calibration);
  EXPECT_EQ(cmd.command.sequence, 17);
  EXPECT_EQ(cmd.command.argument, 120);
  const auto step = ex.on_frame(ack(ids, Opcode::start_calibration, 17, CommandResult::ok), 10.1);
  ASSERT_TRUE(step.done);
  EXPECT_TRUE(step.done->answered);
  EXPECT_EQ(step.done->result, CommandResult::ok);
  EXPECT_EQ(step.done->attempts, 1);
  EXPECT_FALSE(ex.running());
}

TEST(CommandExchange, IgnoresAcksOfOtherSequencesOpcodesAndNodes) {
  const auto ids = can::default_scheme(false, 3);
  const auto profile = make_native_profile(ids);
  CommandExchange ex(*profile, can::kDefaultToolAddress);
  ex.start(Opcode::abort_calibration, 0, 5, 0.0);
  EXPECT_FALSE(ex.on_frame(ack(ids, Opcode::abort_calibration, 6, CommandResult::ok), 0.1).done);
  EXPECT_FALSE(ex.on_frame(ack(ids, Opcode::commit_calibration, 5, CommandResult::ok), 0.1).done);
  EXPECT_FALSE(ex.on_frame(ack(can::default_scheme(false, 4), Opcode::abort_calibration, 5,
                               CommandResult::ok),
                           0.1)
                   .done);
  EXPECT_TRUE(ex.running());
  EXPECT_TRUE(
      ex.on_frame(ack(ids, Opcode::abort_calibration, 5, CommandResult::rejected_in_state), 0.2)
          .done);
}

TEST(CommandExchange, RetriesTheSameFrameOnAMissingAckThenGivesUp) {
  const auto ids = can::default_scheme(false, 0);
  const auto profile = make_native_profile(ids);
  CommandExchange ex(*profile, can::kDefaultToolAddress, RetryPolicy{0.5, 3});
  const can_frame first = ex.start(Opcode::revert_calibration, 42, 200, 1.0);
  EXPECT_FALSE(ex.on_tick(1.4).send);  // not yet
  const auto again = ex.on_tick(1.5);
  ASSERT_TRUE(again.send);
  EXPECT_EQ(again.send->can_id, first.can_id);
  EXPECT_EQ(0, std::memcmp(again.send->data, first.data, 8));  // same Sequence
  EXPECT_EQ(ex.attempts(), 2);
  ASSERT_TRUE(ex.on_tick(2.0).send);
  EXPECT_EQ(ex.attempts(), 3);
  const auto end = ex.on_tick(2.5);
  EXPECT_FALSE(end.send);
  ASSERT_TRUE(end.done);
  EXPECT_FALSE(end.done->answered);
  EXPECT_EQ(end.done->attempts, 3);
}

TEST(CommandExchange, AnAckAfterARetryCountsTheAttempts) {
  const auto ids = can::default_scheme(false, 0);
  const auto profile = make_native_profile(ids);
  CommandExchange ex(*profile, can::kDefaultToolAddress);
  ex.start(Opcode::commit_calibration, 0, 9, 0.0);
  ASSERT_TRUE(ex.on_tick(0.6).send);
  const auto step = ex.on_frame(ack(ids, Opcode::commit_calibration, 9, CommandResult::ok), 0.7);
  ASSERT_TRUE(step.done);
  EXPECT_EQ(step.done->attempts, 2);
}

TEST(CommandExchange, ExtendedIdsTakeOnlyAcksAddressedToOurToolAddress) {
  const auto ids = can::default_scheme(true, 7);
  const auto profile = make_native_profile(ids);
  CommandExchange ex(*profile, 0x80);
  const can_frame f = ex.start(Opcode::request_status, 0, 1, 0.0);
  EXPECT_EQ(f.can_id & CAN_EFF_MASK, 0x18EF0780u);
  EXPECT_FALSE(ex.on_frame(ack(ids, Opcode::request_status, 1, CommandResult::ok, 0x81), 0.1).done);
  EXPECT_TRUE(ex.on_frame(ack(ids, Opcode::request_status, 1, CommandResult::ok, 0x80), 0.1).done);
}

TEST(CommandExchange, SequenceNumbersSkipTheNotAvailableValue) {
  EXPECT_EQ(next_sequence(253), 254);
  EXPECT_EQ(next_sequence(254), 0);
}

}  // namespace
}  // namespace command_exchange_test

}  // namespace cgw::ctl
