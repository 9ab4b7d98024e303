// The calibration session state machine: every opcode in every state, a full swing through the
// real estimator, abort, timeout, commit/revert with their failures, the access key, malformed
// frames, sensor mode switching, and the CalibrationStatus schedule. Every refused command is
// checked to leave the whole state unchanged.
#include "gateway/calibration/calibration_session.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calib/estimate.hpp"
#include "calib/misalignment.hpp"
#include "calib/units.hpp"
#include "can/protocol_enum_names.hpp"

namespace cgw::gateway {
namespace {

using namespace std::chrono_literals;
using calib::deg_to_rad;
using calib::rad_to_deg;
using can::CalibrationState;
using can::CommandResult;
using can::Opcode;

constexpr std::int32_t kKey = 31337;
const SessionClock::time_point kT0{std::chrono::hours(1000)};

SessionSettings test_settings() {
  SessionSettings s;
  s.identity = {"hmr3300", "/dev/ttyUSB0"};
  s.default_timeout = 120s;
  s.target_coverage_deg = 360.0;
  s.min_samples = 60;
  s.status_period_active = 500ms;
  s.status_period_idle = 5s;
  return s;
}

CalibrationRecord record(double alpha_deg, double beta_deg) {
  CalibrationRecord r;
  r.identity = {"hmr3300", "/dev/ttyUSB0"};
  r.misalignment = {deg_to_rad(alpha_deg), deg_to_rad(beta_deg)};
  r.sigma_alpha_rad = deg_to_rad(0.01);
  r.sigma_beta_rad = deg_to_rad(0.01);
  r.quality = calib::Quality::good;
  r.samples = 500;
  r.coverage_deg = 360.0;
  return r;
}

calib::CalibrationResult result(calib::Quality q, std::vector<calib::Reason> reasons = {}) {
  calib::CalibrationResult r;
  r.misalignment = {deg_to_rad(2.0), deg_to_rad(-1.0)};
  r.sigma_alpha_rad = deg_to_rad(0.02);
  r.sigma_beta_rad = deg_to_rad(0.03);
  r.samples = 400;
  r.coverage_deg = 360.0;
  r.quality = q;
  r.reasons = std::move(reasons);
  return r;
}

// Field samples of a level swing of a carrier whose compass is mounted with misalignment `m`:
// m_b = (H cos psi, -H sin psi, V), m_s = M(alpha, beta) m_b (docs/conventions.md), plus noise.
std::vector<Eigen::Vector3d> swing(const calib::Misalignment& m, int n, double arc_deg,
                                   double noise_uT, unsigned seed = 7) {
  constexpr double kH = 20.0;  // uT, horizontal
  constexpr double kV = 44.0;  // uT, down
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_uT);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double psi = deg_to_rad(arc_deg * i / n);
    const Eigen::Vector3d body(kH * std::cos(psi), -kH * std::sin(psi), kV);
    out.push_back(calib::to_sensor_frame(m, body) +
                  Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return out;
}

FieldSample field_only(const Eigen::Vector3d& f) {
  FieldSample s;
  s.field_sensor_uT = f;
  return s;
}

template <class A>
std::vector<A> all(const SessionActions& actions) {
  std::vector<A> out;
  for (const auto& a : actions) {
    if (const auto* x = std::get_if<A>(&a)) out.push_back(*x);
  }
  return out;
}

template <class A>
std::optional<A> only(const SessionActions& actions) {
  const auto v = all<A>(actions);
  EXPECT_LE(v.size(), 1u);
  if (v.empty()) return std::nullopt;
  return v.front();
}

// The one ack of a command's actions.
CommandResult ack(const SessionActions& actions) {
  const auto acks = all<SendAck>(actions);
  EXPECT_EQ(acks.size(), 1u);
  EXPECT_TRUE(!actions.empty() && std::holds_alternative<SendAck>(actions.front()))
      << "the ack must come first";
  return acks.empty() ? CommandResult::malformed : acks.front().result;
}

std::string name(CommandResult r) {
  return std::string(can::wire_name(r));
}

class Harness {
 public:
  explicit Harness(SessionSettings s = test_settings(), SessionStart start = {})
      : session(std::move(s), std::move(start), kT0), now(kT0) {}

  SessionActions handle(const SessionEvent& e) { return session.handle(e, now); }
  SessionActions command(Opcode op, std::int32_t argument = 0, std::uint8_t seq = 1) {
    return handle(Command{op, seq, argument});
  }
  SessionActions advance(SessionClock::duration d) {
    now += d;
    return handle(Tick{});
  }
  CalibrationState state() const { return session.state().state; }
  can::Reason reason() const { return session.state().reason; }

  // Feeds `fields` at 10 Hz; returns every action.
  SessionActions feed(const std::vector<Eigen::Vector3d>& fields) {
    SessionActions out;
    for (const auto& f : fields) {
      now += 100ms;
      for (auto& a : handle(Tick{}))
        out.push_back(std::move(a));
      for (auto& a : handle(field_only(f))) {
        out.push_back(std::move(a));
      }
    }
    return out;
  }

  CalibrationSession session;
  SessionClock::time_point now;
};

// ---- reaching every state -----------------------------------------------------------------

enum class Where { idle, collecting, computing, ready, failed, committed, committing, reverting };

const char* where_name(Where w) {
  switch (w) {
    case Where::idle:
      return "idle";
    case Where::collecting:
      return "collecting";
    case Where::computing:
      return "computing";
    case Where::ready:
      return "ready";
    case Where::failed:
      return "failed";
    case Where::committed:
      return "committed";
    case Where::committing:
      return "committing";
    case Where::reverting:
      return "reverting";
  }
  return "?";
}

// A session in state `w`, with an access key configured and a previous calibration on disk
// (so that only the state decides about Revert).
Harness reach(Where w) {
  SessionSettings s = test_settings();
  s.access_key = kKey;
  SessionStart start;
  start.previous_available = true;
  if (w == Where::committed || w == Where::reverting) start.active = record(0.5, 0.25);
  Harness h(s, start);
  switch (w) {
    case Where::idle:
    case Where::committed:
      break;
    case Where::reverting:
      EXPECT_EQ(ack(h.command(Opcode::revert_calibration, kKey)), CommandResult::ok);
      break;
    case Where::collecting:
    case Where::computing:
    case Where::ready:
    case Where::committing:
    case Where::failed:
      EXPECT_EQ(ack(h.command(Opcode::start_calibration)), CommandResult::ok);
      h.feed(swing({}, 10, 30.0, 0.0));
      if (w == Where::failed) {
        h.advance(121s);
        break;
      }
      if (w == Where::collecting) break;
      EXPECT_EQ(ack(h.command(Opcode::finish_calibration)), CommandResult::ok);
      if (w == Where::computing) break;
      h.handle(ComputeDone{h.session.state().session_id, result(calib::Quality::good)});
      if (w == Where::ready) break;
      EXPECT_EQ(ack(h.command(Opcode::commit_calibration, kKey)), CommandResult::ok);
      break;
  }
  return h;
}

CalibrationState wire_state(Where w) {
  switch (w) {
    case Where::idle:
      return CalibrationState::idle;
    case Where::collecting:
      return CalibrationState::collecting;
    case Where::computing:
      return CalibrationState::computing;
    case Where::ready:
    case Where::committing:
      return CalibrationState::ready;
    case Where::failed:
      return CalibrationState::failed;
    case Where::committed:
    case Where::reverting:
      return CalibrationState::committed;
  }
  return CalibrationState::idle;
}

constexpr auto OK = CommandResult::ok;
constexpr auto RIS = CommandResult::rejected_in_state;

struct Row {
  Where where;
  // Start, Finish, Abort, Commit, Revert, RequestStatus, SetDeclination, AdoptMonitorEstimate
  // (valid arguments; no monitor estimate in any of these states)
  std::array<CommandResult, 8> expected;
};

class EveryOpcodeInEveryState : public ::testing::TestWithParam<Row> {};

TEST_P(EveryOpcodeInEveryState, GivesTheRightResultAndRefusalsChangeNothing) {
  const Row& row = GetParam();
  const std::array<Opcode, 8> opcodes{Opcode::start_calibration,  Opcode::finish_calibration,
                                      Opcode::abort_calibration,  Opcode::commit_calibration,
                                      Opcode::revert_calibration, Opcode::request_status,
                                      Opcode::set_declination,    Opcode::adopt_monitor_estimate};
  const std::array<std::int32_t, 8> arguments{0, 0, 0, kKey, kKey, 0, 250, kKey};
  for (std::size_t i = 0; i < opcodes.size(); ++i) {
    Harness h = reach(row.where);
    ASSERT_EQ(h.state(), wire_state(row.where)) << where_name(row.where);
    SCOPED_TRACE(std::string(where_name(row.where)) + " / " +
                 std::string(can::wire_name(opcodes[i])));
    const SessionState before = h.session.state();
    const SessionActions out = h.command(opcodes[i], arguments[i], 42);
    const CommandResult r = ack(out);
    EXPECT_EQ(r, row.expected[i]) << name(r);
    EXPECT_EQ(all<SendAck>(out).front().sequence, 42);
    EXPECT_EQ(all<SendAck>(out).front().opcode_raw, static_cast<std::uint8_t>(opcodes[i]));
    if (r != OK) {
      EXPECT_TRUE(h.session.state() == before) << "a refused command changed the state";
      EXPECT_EQ(out.size(), 1u) << "a refused command did more than answer";
    }
  }
  // Unknown opcodes, and the wrong key, are refused in every state, changing nothing.
  for (int raw_int : {0, 9, 100, 254, 255}) {
    const auto raw = static_cast<std::uint8_t>(raw_int);
    Harness h = reach(row.where);
    const SessionState before = h.session.state();
    const SessionActions out = h.command(static_cast<Opcode>(raw), 0, 9);
    EXPECT_EQ(ack(out), CommandResult::unknown_opcode) << int{raw};
    EXPECT_EQ(all<SendAck>(out).front().opcode_raw, raw);
    EXPECT_TRUE(h.session.state() == before);
  }
  for (Opcode op :
       {Opcode::commit_calibration, Opcode::revert_calibration, Opcode::adopt_monitor_estimate}) {
    Harness h = reach(row.where);
    const SessionState before = h.session.state();
    EXPECT_EQ(ack(h.command(op, kKey + 1)), CommandResult::not_authorized);
    EXPECT_EQ(ack(h.command(op, 0)), CommandResult::not_authorized);
    EXPECT_TRUE(h.session.state() == before);
  }
  {
    Harness h = reach(row.where);
    const SessionState before = h.session.state();
    const SessionActions out = h.handle(MalformedCommand{std::uint8_t{4}, std::nullopt});
    ASSERT_EQ(out.size(), 1u);
    const auto a = std::get<SendAck>(out.front());
    EXPECT_EQ(a.result, CommandResult::malformed);
    EXPECT_EQ(a.opcode_raw, 4);
    EXPECT_FALSE(a.sequence.has_value());
    EXPECT_TRUE(h.session.state() == before);
  }
}

INSTANTIATE_TEST_SUITE_P(States, EveryOpcodeInEveryState,
                         ::testing::Values(
                             //                Start Finish Abort Commit Revert Status Decl Adopt
                             Row{Where::idle, {OK, RIS, RIS, RIS, OK, OK, OK, RIS}},
                             Row{Where::collecting, {RIS, OK, OK, RIS, RIS, OK, OK, RIS}},
                             Row{Where::computing, {RIS, RIS, OK, RIS, RIS, OK, OK, RIS}},
                             Row{Where::ready, {RIS, RIS, OK, OK, RIS, OK, OK, RIS}},
                             Row{Where::failed, {OK, RIS, OK, RIS, OK, OK, OK, RIS}},
                             Row{Where::committed, {OK, RIS, RIS, RIS, OK, OK, OK, RIS}},
                             Row{Where::committing, {RIS, RIS, RIS, RIS, RIS, OK, OK, RIS}},
                             Row{Where::reverting, {RIS, RIS, RIS, RIS, RIS, OK, OK, RIS}}),
                         [](const ::testing::TestParamInfo<Row>& p) {
                           return std::string(where_name(p.param.where));
                         });

// ---- arguments ----------------------------------------------------------------------------

TEST(CalibrationSession, BadArgumentsAreRefusedAndChangeNothing) {
  struct Case {
    Opcode op;
    std::int32_t argument;
    CommandResult expected;
  };
  for (const Case& c :
       {Case{Opcode::start_calibration, -1, CommandResult::bad_argument},
        Case{Opcode::start_calibration, 3601, CommandResult::bad_argument},
        Case{Opcode::start_calibration, INT32_MIN, CommandResult::bad_argument},
        Case{Opcode::set_declination, 18001, CommandResult::bad_argument},
        Case{Opcode::set_declination, -18001, CommandResult::bad_argument},
        Case{Opcode::set_declination, INT32_MAX, CommandResult::bad_argument},
        Case{Opcode::set_declination, 18000, OK}, Case{Opcode::set_declination, -18000, OK},
        Case{Opcode::start_calibration, 3600, OK}}) {
    Harness h;
    const SessionState before = h.session.state();
    const SessionActions out = h.command(c.op, c.argument);
    EXPECT_EQ(ack(out), c.expected) << can::wire_name(c.op) << " " << c.argument;
    if (c.expected != OK) {
      EXPECT_TRUE(h.session.state() == before);
    }
  }
}

TEST(CalibrationSession, SetDeclinationAppliesHundredthsOfADegree) {
  Harness h;
  const SessionActions out = h.command(Opcode::set_declination, -1234);
  EXPECT_EQ(ack(out), OK);
  const auto d = only<ApplyDeclination>(out);
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d->declination_deg, -12.34);
  EXPECT_DOUBLE_EQ(h.session.state().declination_deg, -12.34);
  EXPECT_EQ(h.state(), CalibrationState::idle);
}

TEST(CalibrationSession, StartTimeoutArgumentOverridesTheDefault) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration, 30)), OK);
  EXPECT_EQ(h.session.state().deadline, kT0 + 30s);
  Harness d;
  ASSERT_EQ(ack(d.command(Opcode::start_calibration, 0)), OK);
  EXPECT_EQ(d.session.state().deadline, kT0 + 120s);  // the configured default
}

TEST(CalibrationSession, WithoutAKeyCommitAndRevertIgnoreTheArgument) {
  Harness h;  // no access key
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.feed(swing({}, 10, 20.0, 0.0));
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  h.handle(ComputeDone{h.session.state().session_id, result(calib::Quality::good)});
  EXPECT_EQ(ack(h.command(Opcode::commit_calibration, 123456)), OK);
}

TEST(CalibrationSession, AuthorizationIsCheckedBeforeTheState) {
  SessionSettings s = test_settings();
  s.access_key = kKey;
  Harness h(s);
  EXPECT_EQ(ack(h.command(Opcode::commit_calibration, 1)), CommandResult::not_authorized);
  EXPECT_EQ(ack(h.command(Opcode::commit_calibration, kKey)), RIS);  // right key, wrong state
}

// ---- the full happy path with the real estimator ------------------------------------------

TEST(CalibrationSession, FullSwingFinishesByItselfRecoversTheMountingAndCommits) {
  const calib::Misalignment truth{deg_to_rad(3.0), deg_to_rad(-2.0)};
  Harness h;
  SessionActions out = h.command(Opcode::start_calibration, 0, 7);
  EXPECT_EQ(ack(out), OK);
  ASSERT_TRUE(only<PublishStatus>(out));
  EXPECT_EQ(only<PublishStatus>(out)->state, CalibrationState::collecting);
  EXPECT_EQ(h.state(), CalibrationState::collecting);

  // 720 samples over a full turn at 10 Hz (72 s), 0.05 uT noise.
  out = h.feed(swing(truth, 720, 360.0, 0.05));
  const auto statuses = all<PublishStatus>(out);
  ASSERT_GE(statuses.size(), 10u);
  // Progress rises while collecting (a refit of the swing circle may re-bin a few samples).
  double last = -1.0;
  for (const auto& st : statuses) {
    if (st.state != CalibrationState::collecting) continue;
    EXPECT_GE(st.progress_pct, last - 2.0);
    last = st.progress_pct;
  }
  EXPECT_GT(last, 80.0);
  EXPECT_EQ(h.state(), CalibrationState::computing) << "did not finish by itself";
  const auto compute = all<StartCompute>(out);
  ASSERT_EQ(compute.size(), 1u);
  EXPECT_EQ(compute[0].session_id, h.session.state().session_id);
  EXPECT_GE(compute[0].samples.size(), 600u);
  EXPECT_LE(compute[0].samples.size(), 720u);
  EXPECT_TRUE(h.session.state().samples.empty());  // handed over, not copied

  // The daemon runs the estimator off the I/O thread and feeds the result back.
  const calib::CalibrationResult r = calib::estimate(compute[0].samples, compute[0].options);
  out = h.handle(ComputeDone{compute[0].session_id, r});
  EXPECT_EQ(h.state(), CalibrationState::ready);
  EXPECT_TRUE(all<ApplyCalibration>(out).empty()) << "a Ready result must not be applied";
  const auto published = only<PublishResult>(out);
  ASSERT_TRUE(published && published->report);
  EXPECT_NEAR(published->report->alpha_deg, 3.0, 0.05);
  EXPECT_NEAR(published->report->beta_deg, -2.0, 0.05);
  EXPECT_GT(published->report->sigma_alpha_deg, 0.0);
  EXPECT_LT(published->report->sigma_alpha_deg, 0.05);
  EXPECT_NEAR(published->report->alpha_deg, 3.0, 5.0 * published->report->sigma_alpha_deg);
  EXPECT_NEAR(published->report->beta_deg, -2.0, 5.0 * published->report->sigma_beta_deg);
  EXPECT_FALSE(published->report->active);

  out = h.command(Opcode::commit_calibration);
  EXPECT_EQ(ack(out), OK);
  const auto write = only<WriteCalibration>(out);
  ASSERT_TRUE(write);
  EXPECT_EQ(write->record.identity, test_settings().identity);
  EXPECT_NEAR(rad_to_deg(write->record.misalignment.alpha_rad), 3.0, 0.05);
  EXPECT_TRUE(all<ApplyCalibration>(out).empty()) << "applied before the durable write";

  out = h.handle(CommitDone{true, false});
  EXPECT_EQ(h.state(), CalibrationState::committed);
  const auto apply = only<ApplyCalibration>(out);
  ASSERT_TRUE(apply);
  EXPECT_EQ(apply->record, write->record);
  ASSERT_TRUE(h.session.state().active);
  EXPECT_EQ(*h.session.state().active, write->record);
  const auto after = only<PublishResult>(out);
  ASSERT_TRUE(after && after->report);
  EXPECT_TRUE(after->report->active);
  EXPECT_EQ(h.session.status().state, CalibrationState::committed);
}

TEST(CalibrationSession, FinishComputesWithWhatWasCollected) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.feed(swing({}, 25, 90.0, 0.0));
  const SessionActions out = h.command(Opcode::finish_calibration);
  EXPECT_EQ(ack(out), OK);
  const auto c = only<StartCompute>(out);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->samples.size(), 25u);
  EXPECT_EQ(h.state(), CalibrationState::computing);
}

TEST(CalibrationSession, ARejectedResultFailsWithItsReasonAndCannotBeCommitted) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.feed(swing({}, 5, 10.0, 0.0));
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  const SessionActions out = h.handle(
      ComputeDone{h.session.state().session_id,
                  result(calib::Quality::rejected,
                         {calib::Reason::too_few_samples, calib::Reason::insufficient_coverage})});
  EXPECT_EQ(h.state(), CalibrationState::failed);
  EXPECT_EQ(h.reason(), can::Reason::too_few_samples);
  const auto st = all<PublishStatus>(out);
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.back().reason, can::Reason::too_few_samples);
  const auto rep = only<PublishResult>(out);
  ASSERT_TRUE(rep && rep->report);
  EXPECT_EQ(rep->report->quality, can::Quality::rejected);
  EXPECT_FALSE(rep->report->active);
  const SessionState before = h.session.state();
  EXPECT_EQ(ack(h.command(Opcode::commit_calibration)), RIS);
  EXPECT_TRUE(h.session.state() == before);
}

TEST(CalibrationSession, APoorResultIsReadyWithItsReason) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.feed(swing({}, 30, 200.0, 0.0));
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  h.handle(ComputeDone{h.session.state().session_id,
                       result(calib::Quality::poor, {calib::Reason::insufficient_coverage})});
  EXPECT_EQ(h.state(), CalibrationState::ready);
  EXPECT_EQ(h.reason(), can::Reason::insufficient_coverage);
  EXPECT_EQ(ack(h.command(Opcode::commit_calibration)), OK);
}

// ---- abort, timeout, stale results ---------------------------------------------------------

// Issue 11, item 5: a random AbortCalibration (no key needed) turned CalibrationStatus from
// Committed to Idle while the committed calibration stayed active.
TEST(CalibrationSession, AbortChangesTheReportedStateWithoutUndoingAnything) {
  SessionStart start;
  start.active = record(0.5, 0.25);
  Harness h(test_settings(), start);
  ASSERT_EQ(h.state(), CalibrationState::committed);
  const SessionActions out = h.command(Opcode::abort_calibration);
  EXPECT_EQ(ack(out), RIS) << "nothing to abort";
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(h.state(), CalibrationState::committed);
  // A session aborted while a calibration is active ends where it began: Committed.
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  ASSERT_EQ(ack(h.command(Opcode::abort_calibration)), OK);
  EXPECT_EQ(h.state(), CalibrationState::committed);
  EXPECT_EQ(h.session.status().samples, record(0.5, 0.25).samples);
  // Without any calibration, Idle; and Idle has nothing to abort either.
  Harness bare;
  ASSERT_EQ(ack(bare.command(Opcode::start_calibration)), OK);
  ASSERT_EQ(ack(bare.command(Opcode::abort_calibration)), OK);
  EXPECT_EQ(bare.state(), CalibrationState::idle);
  EXPECT_EQ(ack(bare.command(Opcode::abort_calibration)), RIS);
}

TEST(CalibrationSession, AbortMidwayReturnsToWhatIsActiveAndChangesNothingElse) {
  SessionStart start;
  start.active = record(0.5, 0.25);
  start.previous_available = true;
  Harness h(test_settings(), start);
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.feed(swing({}, 100, 150.0, 0.0));
  const SessionActions out = h.command(Opcode::abort_calibration);
  EXPECT_EQ(ack(out), OK);
  EXPECT_EQ(h.state(), CalibrationState::committed) << "the active calibration is committed";
  EXPECT_TRUE(all<ApplyCalibration>(out).empty());
  EXPECT_TRUE(all<WriteCalibration>(out).empty());
  EXPECT_TRUE(all<StartCompute>(out).empty());
  ASSERT_TRUE(h.session.state().active);
  EXPECT_EQ(*h.session.state().active, record(0.5, 0.25));
  EXPECT_TRUE(h.session.state().previous_available);
  EXPECT_TRUE(h.session.state().samples.empty());
  EXPECT_EQ(h.session.status().samples, 500u) << "the committed calibration's own figures";
  // The active calibration is still what is reported.
  const auto rep = h.session.result_report();
  ASSERT_TRUE(rep.report);
  EXPECT_TRUE(rep.report->active);
  EXPECT_DOUBLE_EQ(rep.report->alpha_deg, 0.5);
}

TEST(CalibrationSession, AbortWhileComputingDropsTheLateResult) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.feed(swing({}, 30, 60.0, 0.0));
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  const std::uint32_t id = h.session.state().session_id;
  ASSERT_EQ(ack(h.command(Opcode::abort_calibration)), OK);
  const SessionState before = h.session.state();
  EXPECT_TRUE(h.handle(ComputeDone{id, result(calib::Quality::good)}).empty());
  EXPECT_TRUE(h.session.state() == before);
  EXPECT_EQ(h.state(), CalibrationState::idle);
}

TEST(CalibrationSession, AResultOfAnOlderSessionIsIgnored) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  const std::uint32_t old_id = h.session.state().session_id;
  ASSERT_EQ(ack(h.command(Opcode::abort_calibration)), OK);
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  EXPECT_TRUE(h.handle(ComputeDone{old_id, result(calib::Quality::good)}).empty());
  EXPECT_EQ(h.state(), CalibrationState::computing);
  h.handle(ComputeDone{h.session.state().session_id, result(calib::Quality::good)});
  EXPECT_EQ(h.state(), CalibrationState::ready);
}

TEST(CalibrationSession, TimeoutFailsTheCollection) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration, 10)), OK);
  EXPECT_EQ(h.session.next_wakeup(), kT0 + 500ms);  // the next status comes before the timeout
  h.feed(swing({}, 50, 90.0, 0.0));                 // 5 s
  EXPECT_EQ(h.state(), CalibrationState::collecting);
  SessionActions out = h.advance(4900ms);
  EXPECT_EQ(h.state(), CalibrationState::collecting);
  out = h.advance(100ms);  // exactly at the deadline
  EXPECT_EQ(h.state(), CalibrationState::failed);
  EXPECT_EQ(h.reason(), can::Reason::timeout);
  const auto st = all<PublishStatus>(out);
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.front().state, CalibrationState::failed);
  EXPECT_EQ(st.front().reason, can::Reason::timeout);
  EXPECT_EQ(st.front().samples, 50u);  // what it got before failing
  // A sample after the deadline is not taken.
  EXPECT_TRUE(h.handle(FieldSample{}).empty());
}

TEST(CalibrationSession, ASampleArrivingAfterTheDeadlineFailsFirst) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration, 1)), OK);
  h.now += 2s;
  const SessionActions out = h.handle(field_only(Eigen::Vector3d(20, 0, 44)));
  EXPECT_EQ(h.state(), CalibrationState::failed);
  EXPECT_EQ(h.reason(), can::Reason::timeout);
  EXPECT_EQ(h.session.state().coverage.samples, 0u);
  EXPECT_FALSE(all<PublishStatus>(out).empty());
}

TEST(CalibrationSession, NonFiniteSamplesAreIgnored) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.handle(field_only(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 1, 2)));
  h.handle(field_only(Eigen::Vector3d(1, std::numeric_limits<double>::infinity(), 2)));
  EXPECT_TRUE(h.session.state().samples.empty());
}

TEST(CalibrationSession, TheSampleCapFinishesTheCollection) {
  SessionSettings s = test_settings();
  s.max_samples = 100;
  Harness h(s);
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  const SessionActions out = h.feed(swing({}, 100, 45.0, 0.0));
  EXPECT_EQ(h.state(), CalibrationState::computing);
  ASSERT_EQ(all<StartCompute>(out).size(), 1u);
  EXPECT_EQ(all<StartCompute>(out).front().samples.size(), 100u);
}

// ---- commit and revert ---------------------------------------------------------------------

TEST(CalibrationSession, CommitWithoutAReadyResultIsRejectedInState) {
  for (Where w :
       {Where::idle, Where::collecting, Where::computing, Where::failed, Where::committed}) {
    Harness h = reach(w);
    const SessionState before = h.session.state();
    EXPECT_EQ(ack(h.command(Opcode::commit_calibration, kKey)), RIS) << where_name(w);
    EXPECT_TRUE(h.session.state() == before);
  }
}

TEST(CalibrationSession, AFailedDurableWriteStaysReadyWithStorageFailed) {
  Harness h = reach(Where::committing);
  const SessionActions out = h.handle(CommitDone{false, true});
  EXPECT_EQ(h.state(), CalibrationState::ready);
  EXPECT_EQ(h.reason(), can::Reason::storage_failed);
  EXPECT_TRUE(all<ApplyCalibration>(out).empty());
  EXPECT_FALSE(h.session.state().active);
  EXPECT_EQ(all<PublishStatus>(out).back().reason, can::Reason::storage_failed);
  // Once the disk is fixed the same result can be committed.
  EXPECT_EQ(ack(h.command(Opcode::commit_calibration, kKey)), OK);
  h.handle(CommitDone{true, false});
  EXPECT_EQ(h.state(), CalibrationState::committed);
  EXPECT_EQ(h.reason(), can::Reason::none);
}

TEST(CalibrationSession, RevertRestoresThePreviousAndAppliesIt) {
  SessionStart start;
  start.active = record(4.0, 5.0);
  start.previous_available = true;
  Harness h(test_settings(), start);
  EXPECT_EQ(h.state(), CalibrationState::committed);
  SessionActions out = h.command(Opcode::revert_calibration);
  EXPECT_EQ(ack(out), OK);
  EXPECT_TRUE(only<RestorePrevious>(out));
  EXPECT_TRUE(all<ApplyCalibration>(out).empty()) << "applied before the durable restore";

  out = h.handle(RevertDone{record(1.0, 2.0), false});
  const auto apply = only<ApplyCalibration>(out);
  ASSERT_TRUE(apply);
  EXPECT_EQ(apply->record, record(1.0, 2.0));
  EXPECT_EQ(h.state(), CalibrationState::committed);
  const auto rep = only<PublishResult>(out);
  ASSERT_TRUE(rep && rep->report);
  EXPECT_DOUBLE_EQ(rep->report->alpha_deg, 1.0);
  EXPECT_TRUE(rep->report->active);

  // Nothing further back: a second revert is refused and changes nothing.
  const SessionState before = h.session.state();
  EXPECT_EQ(ack(h.command(Opcode::revert_calibration)), RIS);
  EXPECT_TRUE(h.session.state() == before);
}

TEST(CalibrationSession, AFailedRevertKeepsTheActiveCalibration) {
  SessionStart start;
  start.active = record(4.0, 5.0);
  start.previous_available = true;
  Harness h(test_settings(), start);
  ASSERT_EQ(ack(h.command(Opcode::revert_calibration)), OK);
  const SessionActions out = h.handle(RevertDone{std::nullopt, true});
  EXPECT_TRUE(all<ApplyCalibration>(out).empty());
  EXPECT_EQ(*h.session.state().active, record(4.0, 5.0));
  EXPECT_EQ(h.reason(), can::Reason::storage_failed);
  EXPECT_EQ(h.state(), CalibrationState::committed);
}

TEST(CalibrationSession, RevertWithoutAPreviousIsRejectedInState) {
  SessionStart start;
  start.active = record(4.0, 5.0);
  Harness h(test_settings(), start);
  const SessionState before = h.session.state();
  EXPECT_EQ(ack(h.command(Opcode::revert_calibration)), RIS);
  EXPECT_TRUE(h.session.state() == before);
}

TEST(CalibrationSession, ACommitMakesTheOldCalibrationRevertible) {
  SessionStart start;
  start.active = record(4.0, 5.0);
  Harness h(test_settings(), start);
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  h.handle(ComputeDone{h.session.state().session_id, result(calib::Quality::good)});
  ASSERT_EQ(ack(h.command(Opcode::commit_calibration)), OK);
  h.handle(CommitDone{true, true});
  EXPECT_TRUE(h.session.state().previous_available);
  EXPECT_EQ(ack(h.command(Opcode::revert_calibration)), OK);
}

// ---- adopting the mount monitor's estimate ------------------------------------------------

CalibrationRecord swing_record(double alpha_deg, double beta_deg) {
  CalibrationRecord r = record(alpha_deg, beta_deg);
  calib::InPlaneIron iron;
  iron.hard_iron_body_xy = {1.5, -0.5};
  r.in_plane_iron = iron;
  r.swing = SwingGeometry{.circle_centre_sensor_uT = {0.8, -0.4, 44.0},
                          .radius_uT = 20.0,
                          .plane_offset_uT = 44.0,
                          .noise_sigma_uT = 0.1};
  return r;
}

MonitorCandidate candidate(double alpha_deg, double beta_deg) {
  return MonitorCandidate{.misalignment = {deg_to_rad(alpha_deg), deg_to_rad(beta_deg)},
                          .sigma_alpha_rad = deg_to_rad(0.12),
                          .sigma_beta_rad = deg_to_rad(0.1),
                          .samples = 5000,
                          .turning_deg = 4320.0};
}

TEST(CalibrationSession, AdoptMonitorEstimateCommitsTheMonitorsAnglesAndIsRevertible) {
  SessionSettings settings = test_settings();
  settings.access_key = kKey;
  SessionStart start;
  start.active = swing_record(1.0, -0.5);
  Harness h(settings, start);
  EXPECT_TRUE(h.handle(MonitorEstimateChanged{candidate(2.6, 0.7)}).empty());

  SessionActions out = h.command(Opcode::adopt_monitor_estimate, kKey);
  ASSERT_EQ(ack(out), OK);
  const auto write = only<WriteCalibration>(out);
  ASSERT_TRUE(write);
  EXPECT_TRUE(all<ApplyCalibration>(out).empty()) << "applied before the durable write";
  const CalibrationRecord& r = write->record;
  EXPECT_EQ(r.source, CalibrationSource::mount_monitor);
  EXPECT_EQ(r.misalignment, candidate(2.6, 0.7).misalignment);
  EXPECT_EQ(r.sigma_alpha_rad, deg_to_rad(0.12));
  EXPECT_EQ(r.identity, start.active->identity);
  ASSERT_TRUE(r.in_plane_iron);
  EXPECT_EQ(r.in_plane_iron->hard_iron_body_xy, Eigen::Vector2d(1.5, -0.5));
  EXPECT_EQ(r.coverage_deg, 360.0);
  // While the write runs, a second adoption is refused.
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate, kKey)), RIS);

  out = h.handle(CommitDone{true, true});
  const auto apply = only<ApplyCalibration>(out);
  ASSERT_TRUE(apply);
  EXPECT_EQ(apply->record, r);
  EXPECT_EQ(h.state(), CalibrationState::committed);
  EXPECT_EQ(*h.session.state().active, r);
  const auto rep = only<PublishResult>(out);
  ASSERT_TRUE(rep && rep->report);
  EXPECT_NEAR(rep->report->alpha_deg, 2.6, 1e-12);
  EXPECT_TRUE(rep->report->active);
  // The estimate was made against the calibration now replaced: nothing left to adopt.
  EXPECT_FALSE(h.session.state().monitor);
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate, kKey)), RIS);
  // And the swing's calibration comes back with Revert.
  EXPECT_EQ(ack(h.command(Opcode::revert_calibration, kKey)), OK);
  out = h.handle(RevertDone{swing_record(1.0, -0.5), false});
  EXPECT_EQ(only<ApplyCalibration>(out)->record, swing_record(1.0, -0.5));
}

TEST(CalibrationSession, AdoptMonitorEstimateNeedsAnEstimateTheKeyAndNoSession) {
  SessionSettings settings = test_settings();
  settings.access_key = kKey;
  SessionStart start;
  start.active = swing_record(1.0, -0.5);
  Harness h(settings, start);
  const SessionState plain = h.session.state();
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate, kKey)), RIS) << "no estimate yet";
  EXPECT_TRUE(h.session.state() == plain);

  h.handle(MonitorEstimateChanged{candidate(2.0, 0.0)});
  const SessionState with_estimate = h.session.state();
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate, kKey + 1)),
            CommandResult::not_authorized);
  EXPECT_TRUE(h.session.state() == with_estimate);

  // The monitor lost its verdict (e.g. a new reference): nothing to adopt.
  h.handle(MonitorEstimateChanged{std::nullopt});
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate, kKey)), RIS);

  // A swing's result waiting for Commit takes precedence: no adoption behind its back.
  h.handle(MonitorEstimateChanged{candidate(2.0, 0.0)});
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate, kKey)), RIS) << "collecting";
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  h.handle(ComputeDone{h.session.state().session_id, result(calib::Quality::good)});
  ASSERT_EQ(h.state(), CalibrationState::ready);
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate, kKey)), RIS) << "ready";
}

TEST(CalibrationSession, AFailedAdoptionKeepsWhatIsAppliedAndTheEstimate) {
  SessionStart start;
  start.active = swing_record(1.0, -0.5);
  Harness h(test_settings(), start);
  h.handle(MonitorEstimateChanged{candidate(2.6, 0.7)});
  ASSERT_EQ(ack(h.command(Opcode::adopt_monitor_estimate)), OK);
  const SessionActions out = h.handle(CommitDone{false, false});
  EXPECT_TRUE(all<ApplyCalibration>(out).empty());
  EXPECT_EQ(h.state(), CalibrationState::committed);
  EXPECT_EQ(h.reason(), can::Reason::storage_failed);
  EXPECT_EQ(*h.session.state().active, swing_record(1.0, -0.5));
  ASSERT_TRUE(h.session.state().monitor);
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate)), OK) << "tried again once fixed";
}

TEST(CalibrationSession, ASwingCommitDropsTheMonitorsEstimate) {
  SessionStart start;
  start.active = swing_record(1.0, -0.5);
  Harness h(test_settings(), start);
  h.handle(MonitorEstimateChanged{candidate(2.6, 0.7)});
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  h.handle(ComputeDone{h.session.state().session_id, result(calib::Quality::good)});
  ASSERT_EQ(ack(h.command(Opcode::commit_calibration)), OK);
  h.handle(CommitDone{true, true});
  EXPECT_FALSE(h.session.state().monitor);
  EXPECT_EQ(ack(h.command(Opcode::adopt_monitor_estimate)), RIS);
}

TEST(CalibrationSession, CompletionsNobodyAskedForAreIgnored) {
  Harness h;
  const SessionState before = h.session.state();
  EXPECT_TRUE(h.handle(CommitDone{true, true}).empty());
  EXPECT_TRUE(h.handle(RevertDone{record(1, 1), true}).empty());
  EXPECT_TRUE(h.handle(ComputeDone{0, result(calib::Quality::good)}).empty());
  EXPECT_TRUE(h.session.state() == before);
}

// ---- the sensor ------------------------------------------------------------------------------

TEST(CalibrationSession, AnAttitudeOnlySensorIsSwitchedToFieldModeAndBack) {
  SessionSettings s = test_settings();
  s.sensor_mode_switch_allowed = true;
  Harness h(s);
  h.handle(SensorOutputChanged{SensorOutput::attitude_only});
  SessionActions out = h.command(Opcode::start_calibration);
  EXPECT_EQ(ack(out), OK);
  const auto to_field = only<SwitchSensorMode>(out);
  ASSERT_TRUE(to_field);
  EXPECT_EQ(to_field->to, SensorMode::field);
  h.handle(SensorOutputChanged{SensorOutput::field});
  h.feed(swing({}, 20, 40.0, 0.0));
  out = h.command(Opcode::finish_calibration);
  const auto back = only<SwitchSensorMode>(out);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->to, SensorMode::attitude);
  EXPECT_FALSE(h.session.state().sensor_mode_switched);

  // The same on abort and on timeout.
  for (bool abort : {true, false}) {
    Harness g(s);
    g.handle(SensorOutputChanged{SensorOutput::attitude_only});
    ASSERT_EQ(ack(g.command(Opcode::start_calibration, 5)), OK);
    const SessionActions end = abort ? g.command(Opcode::abort_calibration) : g.advance(6s);
    const auto sw = only<SwitchSensorMode>(end);
    ASSERT_TRUE(sw) << (abort ? "abort" : "timeout");
    EXPECT_EQ(sw->to, SensorMode::attitude);
  }
}

TEST(CalibrationSession, AnAttitudeOnlySensorWithoutPermissionIsRefusedWithAReason) {
  Harness h;  // switching not allowed
  h.handle(SensorOutputChanged{SensorOutput::attitude_only});
  const SessionState before = h.session.state();
  const SessionActions out = h.command(Opcode::start_calibration);
  EXPECT_EQ(ack(out), RIS);
  const auto st = only<PublishStatus>(out);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->reason, can::Reason::attitude_only_sensor);
  EXPECT_EQ(st->state, CalibrationState::idle);
  EXPECT_TRUE(all<SwitchSensorMode>(out).empty());
  EXPECT_TRUE(h.session.state() == before);
}

TEST(CalibrationSession, LosingTheSensorFailsTheCollection) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.feed(swing({}, 20, 40.0, 0.0));
  const SessionActions out = h.handle(SensorStateChanged{can::SensorState::disconnected});
  EXPECT_EQ(h.state(), CalibrationState::failed);
  EXPECT_EQ(h.reason(), can::Reason::sensor_lost);
  EXPECT_EQ(only<PublishStatus>(out)->reason, can::Reason::sensor_lost);
  // And a calibration cannot start while it is gone.
  const SessionState before = h.session.state();
  const SessionActions refused = h.command(Opcode::start_calibration);
  EXPECT_EQ(ack(refused), RIS);
  EXPECT_EQ(only<PublishStatus>(refused)->reason, can::Reason::sensor_lost);
  EXPECT_TRUE(h.session.state() == before);
  h.handle(SensorStateChanged{can::SensorState::ok});
  EXPECT_EQ(ack(h.command(Opcode::start_calibration)), OK);
}

TEST(CalibrationSession, NoDataDoesNotFailTheCollection) {
  Harness h;
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.handle(SensorStateChanged{can::SensorState::no_data});
  EXPECT_EQ(h.state(), CalibrationState::collecting);
}

TEST(CalibrationSession, SamplesConvertToEventsAndOutputKinds) {
  serial::CompassSample field;
  field.field_sensor_uT = Eigen::Vector3d(1, 2, 3);
  field.pitch_sensor_deg = 1.5;
  const auto f = field_sample_of(field);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->field_sensor_uT, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(f->pitch_sensor_deg, 1.5);
  EXPECT_EQ(output_of(field), SensorOutput::field);
  serial::CompassSample attitude;
  attitude.heading_sensor_deg = 123.4;
  EXPECT_FALSE(field_sample_of(attitude));
  EXPECT_EQ(output_of(attitude), SensorOutput::attitude_only);
  EXPECT_EQ(output_of(serial::CompassSample{}), SensorOutput::unknown);
}

// ---- the CalibrationStatus schedule --------------------------------------------------------

std::size_t statuses_over(Harness& h, SessionClock::duration total, SessionClock::duration step) {
  std::size_t n = 0;
  for (auto t = SessionClock::duration::zero(); t < total; t += step) {
    n += all<PublishStatus>(h.advance(step)).size();
  }
  return n;
}

TEST(CalibrationSession, StatusIsAnnouncedAtStartThenEveryFiveSecondsWhenIdle) {
  Harness h;
  EXPECT_EQ(h.session.next_wakeup(), kT0);
  EXPECT_EQ(all<PublishStatus>(h.handle(Tick{})).size(), 1u);  // the first Tick announces
  EXPECT_EQ(h.session.next_wakeup(), kT0 + 5s);
  EXPECT_EQ(statuses_over(h, 60s, 100ms), 12u);  // 0.2 Hz
}

TEST(CalibrationSession, StatusGoesAtTwoHertzWhileCollecting) {
  Harness h;
  h.handle(Tick{});
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  EXPECT_EQ(h.session.next_wakeup(), kT0 + 500ms);
  EXPECT_EQ(statuses_over(h, 10s, 50ms), 20u);  // 2 Hz
  ASSERT_EQ(ack(h.command(Opcode::finish_calibration)), OK);
  EXPECT_EQ(statuses_over(h, 5s, 50ms), 10u);  // still 2 Hz while computing
  h.handle(ComputeDone{h.session.state().session_id, result(calib::Quality::good)});
  EXPECT_EQ(statuses_over(h, 20s, 50ms), 4u);  // back to 0.2 Hz
}

TEST(CalibrationSession, EveryStateChangeIsPublishedAtOnce) {
  Harness h;
  h.handle(Tick{});
  SessionActions out = h.command(Opcode::start_calibration);
  ASSERT_TRUE(only<PublishStatus>(out));
  EXPECT_EQ(only<PublishStatus>(out)->state, CalibrationState::collecting);
  out = h.command(Opcode::finish_calibration);
  EXPECT_EQ(only<PublishStatus>(out)->state, CalibrationState::computing);
  out = h.handle(ComputeDone{h.session.state().session_id, result(calib::Quality::good)});
  EXPECT_EQ(only<PublishStatus>(out)->state, CalibrationState::ready);
  out = h.command(Opcode::abort_calibration);
  EXPECT_EQ(only<PublishStatus>(out)->state, CalibrationState::idle);
}

TEST(CalibrationSession, RequestStatusAnswersStatusAndResultWithoutChangingAnything) {
  SessionStart start;
  start.active = record(0.75, -0.5);
  Harness h(test_settings(), start);
  h.handle(Tick{});
  const SessionState before = h.session.state();
  const SessionActions out = h.command(Opcode::request_status);
  EXPECT_EQ(ack(out), OK);
  const auto st = only<PublishStatus>(out);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, CalibrationState::committed);
  EXPECT_EQ(st->samples, 500u);
  EXPECT_DOUBLE_EQ(st->coverage_deg, 360.0);
  const auto rep = only<PublishResult>(out);
  ASSERT_TRUE(rep && rep->report);
  EXPECT_DOUBLE_EQ(rep->report->alpha_deg, 0.75);
  EXPECT_DOUBLE_EQ(rep->report->beta_deg, -0.5);
  EXPECT_TRUE(rep->report->active);
  EXPECT_TRUE(h.session.state() == before);

  Harness empty;
  EXPECT_FALSE(only<PublishResult>(empty.command(Opcode::request_status))->report)
      << "no calibration at all: the result is sent not-available";
}

// Issue 11, item 10: RequestStatus with no calibration answered Quality = Rejected. The session
// sends no result at all (PublishResult without a report), so every CalibrationResult signal,
// Quality included, is to go out not-available; the status says Idle with nothing collected.
TEST(CalibrationSession, NotAvailableIsNotOk) {
  Harness h;
  h.handle(Tick{});
  const SessionActions out = h.command(Opcode::request_status);
  EXPECT_EQ(ack(out), CommandResult::ok);
  const auto rep = only<PublishResult>(out);
  ASSERT_TRUE(rep);
  EXPECT_FALSE(rep->report) << "no calibration: no quality to report, not Rejected";
  const auto st = only<PublishStatus>(out);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, CalibrationState::idle);
  EXPECT_EQ(st->reason, can::Reason::none);
  EXPECT_EQ(st->samples, 0u);
  EXPECT_DOUBLE_EQ(st->progress_pct, 0.0);
  EXPECT_DOUBLE_EQ(st->coverage_deg, 0.0);
}

TEST(CalibrationSession, ProgressCombinesCoverageAndSampleCount) {
  SessionSettings s = test_settings();
  s.min_samples = 200;
  Harness h(s);
  ASSERT_EQ(ack(h.command(Opcode::start_calibration)), OK);
  h.feed(swing({}, 50, 180.0, 0.0));  // half the turn, a quarter of the samples
  const PublishStatus st = h.session.status();
  EXPECT_EQ(st.samples, 50u);
  EXPECT_NEAR(st.progress_pct, 25.0, 1e-9);
  EXPECT_GT(st.coverage_deg, 150.0);
}

}  // namespace
}  // namespace cgw::gateway
