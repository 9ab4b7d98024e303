// compass-ctl's words: every reason code and result has its own text, RejectedInState is
// explained with the state, a retried command refused because it was already taken counts as
// done, and the integrity report (the CompassIntegrity pages) reads as sentences with its
// numbers.
#include "tools/compass-ctl/ctl_words.hpp"

#include <set>

#include <gtest/gtest.h>

namespace cgw::ctl {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace ctl_words_test {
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

TEST(CtlWords, OnlyTheDtcsOfAGatewayThatCannotWorkAreFaults) {
  EXPECT_TRUE(dtc_is_fault(520192, 9));    // no valid data
  EXPECT_TRUE(dtc_is_fault(520196, 9));    // CAN frames dropped
  EXPECT_FALSE(dtc_is_fault(520195, 13));  // no calibration
  EXPECT_FALSE(dtc_is_fault(520197, 13));  // mount shift suspected
  EXPECT_FALSE(dtc_is_fault(520197, 2));   // estimates disagree
  EXPECT_FALSE(dtc_is_fault(520198, 2));   // field disturbed
  EXPECT_TRUE(dtc_is_fault(520199, 1));    // not one of the gateway's
}

TEST(CtlWords, AdoptRefusedIsExplainedByTheStateItWasRefusedIn) {
  const auto refused = [](std::optional<CalibrationState> s) {
    return ack_words(Opcode::adopt_monitor_estimate, CommandResult::rejected_in_state, s);
  };
  EXPECT_EQ(refused(CalibrationState::committed),
            "AdoptMonitorEstimate refused: the mount monitor has no verdict yet (not enough "
            "turning since the last calibration, or a calibration without a swing to compare "
            "with) (gateway: a calibration is committed and applied)");
  EXPECT_NE(refused(CalibrationState::idle).find("no calibration is applied"), std::string::npos);
  EXPECT_NE(refused(CalibrationState::collecting).find("session is running (abort it first)"),
            std::string::npos);
  EXPECT_NE(refused(CalibrationState::ready).find("result is ready"), std::string::npos);
  // Without a state every possible cause is named.
  const std::string unknown = refused(std::nullopt);
  EXPECT_NE(unknown.find("no verdict yet"), std::string::npos);
  EXPECT_NE(unknown.find("no calibration is applied"), std::string::npos);
  EXPECT_NE(unknown.find("session is running"), std::string::npos);
  EXPECT_NE(ack_words(Opcode::adopt_monitor_estimate, CommandResult::not_authorized, std::nullopt)
                .find("--key"),
            std::string::npos);
  // A lost ack whose retry finds the calibration committed: taken.
  EXPECT_TRUE(interpret_ack(Opcode::adopt_monitor_estimate, CommandResult::rejected_in_state, 2,
                            CalibrationState::committed)
                  .success);
}

can::CompassIntegrityMountMsg mount_page(can::MountState state) {
  can::CompassIntegrityMountMsg m;
  m.state = state;
  m.alpha_deg = 1.02;
  m.beta_deg = -0.48;
  m.sigma_alpha_deg = 0.11;
  m.sigma_beta_deg = 0.09;
  m.window_turning_deg = 2880.0;
  return m;
}

TEST(CtlWords, MountMonitorInWordsForEachState) {
  using can::MountState;
  EXPECT_EQ(mount_words(mount_page(MountState::consistent)),
            "consistent with the calibration (alpha 1.02° ± 0.11°, beta -0.48° ± 0.09°, 2880° of "
            "turning)");
  can::CalibrationResultMsg applied{1.0, -0.5, 0.02, 0.02, can::Quality::good, true};
  auto shifted = mount_page(MountState::shift_suspected);
  shifted.alpha_deg = 2.61;
  shifted.beta_deg = -0.68;
  shifted.window_turning_deg = 4319.6;
  EXPECT_EQ(mount_words(shifted, applied),
            "SHIFT SUSPECTED: alpha 2.61° ± 0.11°, beta -0.68° ± 0.09° against the applied 1.00°, "
            "-0.50° (4320° of turning); adopt the estimate with `compass-ctl adopt`");
  // A result that is not applied (a swing's, Ready) is no reference for the shift.
  applied.active = false;
  EXPECT_EQ(mount_words(shifted, applied).find("against"), std::string::npos);

  // Unknown: how far the window is from a verdict, by the monitor's own rule (4 x 360°).
  can::CompassIntegrityMountMsg early;
  early.state = MountState::unknown;
  early.window_turning_deg = 721.0;
  EXPECT_EQ(mount_words(early), "not enough turning yet (721° of the 1440° a verdict needs)");
  early.window_turning_deg.reset();
  EXPECT_EQ(mount_words(early), "not enough turning yet (n/a of the 1440° a verdict needs)");
  can::CompassIntegrityMountMsg none;  // NoReference, nothing available
  EXPECT_EQ(mount_words(none), "not monitored (no calibration with a swing to compare with)");
  none.state = static_cast<MountState>(5);
  EXPECT_NE(mount_words(none).find("unknown to this version"), std::string::npos);
}

TEST(CtlWords, TiltEstimateAgreesDisagreesOrIsMissing) {
  const auto magnetic = mount_page(can::MountState::consistent);
  can::CompassIntegrityTiltMsg t;
  EXPECT_EQ(tilt_words(t, magnetic),
            "no estimate (the device reports no tilt, or not enough turning yet)");
  t.alpha_deg = 1.1;
  t.beta_deg = -0.4;
  t.sigma_alpha_deg = 0.3;
  t.sigma_beta_deg = 0.25;
  EXPECT_EQ(tilt_words(t, magnetic),
            "alpha 1.10° ± 0.30°, beta -0.40° ± 0.25° from the mean tilt over driving; agrees "
            "with the magnetic estimate");
  // Nothing to agree with: no claim either way.
  can::CompassIntegrityMountMsg early;
  early.state = can::MountState::unknown;
  EXPECT_EQ(tilt_words(t, early),
            "alpha 1.10° ± 0.30°, beta -0.40° ± 0.25° from the mean tilt over driving");
  EXPECT_EQ(tilt_words(t, std::nullopt), tilt_words(t, early));
  // No calibration to compare with: nothing is monitored, said once more.
  EXPECT_EQ(tilt_words(t, can::CompassIntegrityMountMsg{}),
            "not monitored (no calibration with a swing to compare with)");
  t.estimates_disagree = true;
  EXPECT_NE(tilt_words(t, magnetic)
                .find("; DISAGREES with the magnetic estimate by more than 4σ: "
                      "the accelerometer and the magnetometer are not aligned"),
            std::string::npos);
}

TEST(CtlWords, MagneticFieldDisturbedOrAsCalibrated) {
  can::CompassIntegrityDisturbanceMsg d;
  d.disturbances = 0;
  EXPECT_EQ(field_words(d),
            "not checked (no calibration with a swing, or no field sample yet), 0 disturbances "
            "since start");
  d.magnitude_deviation_uT = 0.05;
  d.inclination_deviation_deg = -0.1;
  d.heading_sigma_deg = 0.15;
  d.disturbances = 1;
  EXPECT_EQ(field_words(d), "as calibrated, heading ± 0.15° (1σ), 1 disturbance since start");
  d.disturbed = true;
  d.magnitude_deviation_uT = 4.9;
  d.inclination_deviation_deg = -2.1;
  d.heading_sigma_deg = 14.2;
  d.disturbances = 3;
  EXPECT_EQ(field_words(d),
            "DISTURBED (magnitude +4.9 µT, inclination -2.1°), the heading is the measured one, "
            "degraded, heading ± 14.20° (1σ), 3 disturbances since start");
  d.magnitude_deviation_uT.reset();
  d.heading_sigma_deg.reset();
  d.disturbances.reset();
  EXPECT_EQ(field_words(d),
            "DISTURBED (magnitude n/a, inclination -2.1°), the heading is the measured one, "
            "degraded, disturbances n/a");
}

}  // namespace
}  // namespace ctl_words_test

}  // namespace cgw::ctl
