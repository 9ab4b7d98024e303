// compass-ctl's words: every reason code and result has its own text, RejectedInState is
// explained with the state, and a retried command refused because it was already taken counts
// as done.
#include "tools/compass-ctl/ctl_words.hpp"

#include <set>

#include <gtest/gtest.h>

namespace cgw::ctl {
namespace {

using can::CalibrationState;
using can::CommandResult;
using can::Opcode;
using can::Reason;

TEST(CtlWords, CoverageAdviceNamesTheArcWhileCollectingAndAtTheEnd) {
  EXPECT_EQ(reason_words(Reason::insufficient_coverage, 212.4, true),
            "only 212° of the circle covered — keep turning");
  EXPECT_NE(reason_words(Reason::insufficient_coverage, 212.4, false).find("full circle"),
            std::string::npos);
  EXPECT_EQ(reason_words(Reason::field_nearly_parallel_to_axis, std::nullopt, false)
                .rfind("rejected: the turn axis is almost along the field", 0),
            0u);
}

TEST(CtlWords, EveryReasonCodeHasItsOwnText) {
  std::set<std::string> texts;
  for (int r = 0; r <= 12; ++r) {
    texts.insert(reason_words(static_cast<Reason>(r), std::nullopt, false));
  }
  EXPECT_EQ(texts.size(), 13u);
  EXPECT_NE(reason_words(static_cast<Reason>(99), std::nullopt, false).find("99"),
            std::string::npos);
}

TEST(CtlWords, RejectedInStateIsExplainedWithTheState) {
  EXPECT_EQ(ack_words(Opcode::commit_calibration, CommandResult::rejected_in_state,
                      CalibrationState::failed),
            "CommitCalibration refused: there is no good or poor result ready to commit "
            "(gateway: the last calibration failed)");
  EXPECT_EQ(ack_words(Opcode::abort_calibration, CommandResult::ok, std::nullopt),
            "AbortCalibration accepted");
  EXPECT_NE(ack_words(Opcode::revert_calibration, CommandResult::not_authorized, std::nullopt)
                .find("access key"),
            std::string::npos);
}

TEST(CtlWords, ARefusedRetryOfACommandAlreadyTakenIsSuccess) {
  // First attempt taken, its ack lost; the retry finds the session collecting.
  const auto v = interpret_ack(Opcode::start_calibration, CommandResult::rejected_in_state, 2,
                               CalibrationState::collecting);
  EXPECT_TRUE(v.success);
  EXPECT_NE(v.words.find("earlier attempt"), std::string::npos);
  // The same answer on a first attempt is a real refusal.
  EXPECT_FALSE(interpret_ack(Opcode::start_calibration, CommandResult::rejected_in_state, 1,
                             CalibrationState::collecting)
                   .success);
  // A retry refused in a state the command does not lead to is a refusal too.
  EXPECT_FALSE(interpret_ack(Opcode::commit_calibration, CommandResult::rejected_in_state, 2,
                             CalibrationState::failed)
                   .success);
}

}  // namespace
}  // namespace cgw::ctl
