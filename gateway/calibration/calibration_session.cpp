#include "gateway/calibration/calibration_session.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "calib/units.hpp"
#include "gateway/calibration/wire_mapping.hpp"

namespace cgw::gateway {
namespace {

using can::CalibrationState;
using can::CommandResult;
using can::Opcode;

// SetDeclination's Argument is in 0.01 degrees.
constexpr std::int32_t kMaxDeclinationCentideg = 18000;

bool same_sample(const calib::CalibrationSample& a, const calib::CalibrationSample& b) noexcept {
  return a.field_sensor == b.field_sensor && a.pitch_sensor_deg == b.pitch_sensor_deg &&
         a.roll_sensor_deg == b.roll_sensor_deg && a.accel_sensor == b.accel_sensor &&
         a.ref_heading_magnetic_deg == b.ref_heading_magnetic_deg && a.time_s == b.time_s;
}

bool same_coverage(const calib::CoverageStatus& a, const calib::CoverageStatus& b) noexcept {
  return a.coverage_deg == b.coverage_deg && a.largest_gap_deg == b.largest_gap_deg &&
         a.samples == b.samples && a.plane_known == b.plane_known;
}

bool same_result(const std::optional<calib::CalibrationResult>& oa,
                 const std::optional<calib::CalibrationResult>& ob) noexcept {
  if (oa.has_value() != ob.has_value()) return false;
  if (!oa) return true;
  const auto& a = *oa;
  const auto& b = *ob;
  // The scalar and vector members that the session reads or reports; the optional diagnostics
  // (iron, deviation, accel check) are carried, never modified, by the session.
  return a.method == b.method && a.misalignment == b.misalignment &&
         a.sigma_alpha_rad == b.sigma_alpha_rad && a.sigma_beta_rad == b.sigma_beta_rad &&
         a.samples == b.samples && a.coverage_deg == b.coverage_deg &&
         a.largest_gap_deg == b.largest_gap_deg && a.radius == b.radius &&
         a.plane_offset == b.plane_offset && a.residual_rms == b.residual_rms &&
         a.normal == b.normal && a.circle_centre_sensor == b.circle_centre_sensor &&
         a.quality == b.quality && a.reasons == b.reasons &&
         a.iterations.size() == b.iterations.size() &&
         same_in_plane_iron(a.in_plane_iron, b.in_plane_iron) &&
         a.deviation.has_value() == b.deviation.has_value() &&
         a.accel_check.has_value() == b.accel_check.has_value();
}

double progress_pct(double coverage_deg, std::size_t samples, const SessionSettings& s) {
  const double by_coverage = coverage_deg / s.target_coverage_deg;
  const double by_samples =
      static_cast<double>(samples) / static_cast<double>(std::max<std::uint32_t>(s.min_samples, 1));
  return std::clamp(100.0 * std::min(by_coverage, by_samples), 0.0, 100.0);
}

ResultReport report_of(const calib::CalibrationResult& r) {
  return {calib::rad_to_deg(r.misalignment.alpha_rad),
          calib::rad_to_deg(r.misalignment.beta_rad),
          calib::rad_to_deg(r.sigma_alpha_rad),
          calib::rad_to_deg(r.sigma_beta_rad),
          to_wire(r.quality),
          false};
}

ResultReport report_of(const CalibrationRecord& r) {
  return {calib::rad_to_deg(r.misalignment.alpha_rad),
          calib::rad_to_deg(r.misalignment.beta_rad),
          calib::rad_to_deg(r.sigma_alpha_rad),
          calib::rad_to_deg(r.sigma_beta_rad),
          to_wire(r.quality),
          true};
}

bool finite(const Eigen::Vector3d& v) noexcept {
  return v.allFinite();
}

}  // namespace

bool operator==(const SessionState& a, const SessionState& b) noexcept {
  return a.state == b.state && a.reason == b.reason && a.session_id == b.session_id &&
         std::equal(a.samples.begin(), a.samples.end(), b.samples.begin(), b.samples.end(),
                    same_sample) &&
         same_coverage(a.coverage, b.coverage) && a.deadline == b.deadline &&
         same_result(a.result, b.result) && a.writing == b.writing && a.active == b.active &&
         a.previous_available == b.previous_available && a.store_operation == b.store_operation &&
         a.sensor_state == b.sensor_state && a.sensor_output == b.sensor_output &&
         a.sensor_mode_switched == b.sensor_mode_switched &&
         a.declination_deg == b.declination_deg && a.next_status_due == b.next_status_due &&
         a.monitor == b.monitor;
}

std::optional<FieldSample> field_sample_of(const serial::CompassSample& sample) noexcept {
  if (!sample.field_sensor_uT) return std::nullopt;
  return FieldSample{*sample.field_sensor_uT, sample.pitch_sensor_deg, sample.roll_sensor_deg,
                     sample.accel_sensor_g};
}

SensorOutput output_of(const serial::CompassSample& sample) noexcept {
  if (sample.field_sensor_uT) return SensorOutput::field;
  if (sample.heading_sensor_deg) return SensorOutput::attitude_only;
  return SensorOutput::unknown;
}

CalibrationSession::CalibrationSession(SessionSettings settings, SessionStart start,
                                       SessionClock::time_point now)
    : settings_(std::move(settings)) {
  s_.active = std::move(start.active);
  s_.previous_available = start.previous_available;
  s_.state = resting_state();
  s_.declination_deg = settings_.declination_deg;
  s_.next_status_due = now;  // announce the state at the first Tick
  tracker_.reset();
}

SessionActions CalibrationSession::handle(const SessionEvent& event, SessionClock::time_point now) {
  SessionActions out;
  // Time-driven transitions first, so that nothing is accepted after the deadline.
  if (s_.state == CalibrationState::collecting && now >= s_.deadline) {
    fail(can::Reason::timeout, now, out);
  }
  std::visit([&](const auto& e) { on(e, now, out); }, event);
  return out;
}

SessionClock::time_point CalibrationSession::next_wakeup() const noexcept {
  if (s_.state == CalibrationState::collecting) return std::min(s_.next_status_due, s_.deadline);
  return s_.next_status_due;
}

PublishStatus CalibrationSession::status() const noexcept {
  PublishStatus st;
  st.state = s_.state;
  st.reason = s_.reason;
  if (s_.state == CalibrationState::committed && s_.active) {
    // The committed calibration's own collection figures.
    st.coverage_deg = s_.active->coverage_deg;
    st.samples = static_cast<std::uint32_t>(std::min<std::size_t>(s_.active->samples, UINT32_MAX));
  } else if (s_.state != CalibrationState::idle) {
    st.coverage_deg = s_.coverage.coverage_deg;
    st.samples = static_cast<std::uint32_t>(std::min<std::size_t>(s_.coverage.samples, UINT32_MAX));
  }
  st.progress_pct = s_.state == CalibrationState::idle
                        ? 0.0
                        : progress_pct(st.coverage_deg, st.samples, settings_);
  return st;
}

PublishResult CalibrationSession::result_report() const noexcept {
  if (s_.result) return {report_of(*s_.result)};
  if (s_.active) return {report_of(*s_.active)};
  return {};
}

// ---- commands -----------------------------------------------------------------------------

void CalibrationSession::on(const Command& c, SessionClock::time_point now, SessionActions& out) {
  // The ack goes first so that the tool sees it before any status the command causes.
  const std::size_t ack_at = out.size();
  out.emplace_back(SendAck{static_cast<std::uint8_t>(c.opcode), c.sequence, CommandResult::ok});
  const CommandResult result = decide(c, now, out);
  std::get<SendAck>(out[ack_at]).result = result;
}

CommandResult CalibrationSession::decide(const Command& c, SessionClock::time_point now,
                                         SessionActions& out) {
  const bool busy = s_.store_operation != StoreOperation::none;
  const bool authorized = !settings_.access_key || c.argument == *settings_.access_key;
  switch (c.opcode) {
    case Opcode::start_calibration: {
      if (c.argument < 0 || c.argument > kMaxCalibrationTimeoutS) {
        return CommandResult::bad_argument;
      }
      const bool may_start =
          !busy && (s_.state == CalibrationState::idle || s_.state == CalibrationState::failed ||
                    s_.state == CalibrationState::committed);
      if (!may_start) return CommandResult::rejected_in_state;
      // A sensor that cannot deliver the field: refuse, and say why in a one-off status.
      can::Reason refusal = can::Reason::none;
      if (s_.sensor_state == can::SensorState::disconnected) {
        refusal = can::Reason::sensor_lost;
      } else if (s_.sensor_output == SensorOutput::attitude_only &&
                 !settings_.sensor_mode_switch_allowed) {
        refusal = can::Reason::attitude_only_sensor;
      }
      if (refusal != can::Reason::none) {
        PublishStatus st = status();
        st.reason = refusal;
        out.emplace_back(st);
        return CommandResult::rejected_in_state;
      }
      const auto timeout =
          c.argument == 0 ? settings_.default_timeout : std::chrono::seconds(c.argument);
      start_collecting(timeout, now, out);
      return CommandResult::ok;
    }
    case Opcode::finish_calibration:
      if (s_.state != CalibrationState::collecting) return CommandResult::rejected_in_state;
      finish_collecting(now, out);
      return CommandResult::ok;
    case Opcode::abort_calibration:
      // Abort ends a session (collecting, computing, a result waiting for Commit, or a failure
      // still on display); it never touches what is applied. Idle and Committed have nothing to
      // abort: answering Ok there and reporting Idle while a calibration stays active was the
      // bug (issue 11, item 5). No key: any tool must be able to stop a swing it did not start.
      if (busy || s_.state == CalibrationState::idle || s_.state == CalibrationState::committed) {
        return CommandResult::rejected_in_state;
      }
      if (s_.state == CalibrationState::collecting) end_collection(out);
      s_.samples.clear();
      s_.result.reset();
      enter(resting_state(), can::Reason::none, now, out);
      return CommandResult::ok;
    case Opcode::commit_calibration: {
      if (!authorized) return CommandResult::not_authorized;
      const bool committable = s_.state == CalibrationState::ready && s_.result &&
                               s_.result->quality != calib::Quality::rejected;
      if (busy || !committable) return CommandResult::rejected_in_state;
      s_.store_operation = StoreOperation::committing;
      s_.writing = make_record(*s_.result, settings_.identity);
      out.emplace_back(WriteCalibration{*s_.writing});
      return CommandResult::ok;
    }
    case Opcode::revert_calibration: {
      if (!authorized) return CommandResult::not_authorized;
      const bool revertible = s_.state == CalibrationState::idle ||
                              s_.state == CalibrationState::failed ||
                              s_.state == CalibrationState::committed;
      if (busy || !revertible || !s_.previous_available) return CommandResult::rejected_in_state;
      s_.store_operation = StoreOperation::reverting;
      out.emplace_back(RestorePrevious{});
      return CommandResult::ok;
    }
    case Opcode::adopt_monitor_estimate: {
      if (!authorized) return CommandResult::not_authorized;
      const bool resting = s_.state == CalibrationState::idle ||
                           s_.state == CalibrationState::failed ||
                           s_.state == CalibrationState::committed;
      if (busy || !resting || !s_.active || !s_.monitor) return CommandResult::rejected_in_state;
      s_.store_operation = StoreOperation::adopting;
      s_.writing = record_from_monitor(*s_.active, *s_.monitor);
      out.emplace_back(WriteCalibration{*s_.writing});
      return CommandResult::ok;
    }
    case Opcode::request_status:
      out.emplace_back(status());
      out.emplace_back(result_report());
      return CommandResult::ok;
    case Opcode::set_declination:
      if (c.argument < -kMaxDeclinationCentideg || c.argument > kMaxDeclinationCentideg) {
        return CommandResult::bad_argument;
      }
      s_.declination_deg = static_cast<double>(c.argument) / 100.0;
      out.emplace_back(ApplyDeclination{s_.declination_deg});
      return CommandResult::ok;
  }
  return CommandResult::unknown_opcode;
}

void CalibrationSession::on(const MalformedCommand& c, SessionClock::time_point,
                            SessionActions& out) {
  out.emplace_back(SendAck{c.opcode_raw, c.sequence, CommandResult::malformed});
}

// ---- collection ---------------------------------------------------------------------------

void CalibrationSession::start_collecting(std::chrono::seconds timeout,
                                          SessionClock::time_point now, SessionActions& out) {
  ++s_.session_id;
  s_.samples.clear();
  s_.result.reset();
  tracker_.reset();
  s_.coverage = tracker_.status();
  s_.deadline = now + timeout;
  if (s_.sensor_output == SensorOutput::attitude_only && settings_.sensor_mode_switch_allowed) {
    s_.sensor_mode_switched = true;
    out.emplace_back(SwitchSensorMode{SensorMode::field});
  }
  enter(CalibrationState::collecting, can::Reason::none, now, out);
}

void CalibrationSession::on(const FieldSample& f, SessionClock::time_point now,
                            SessionActions& out) {
  if (s_.state != CalibrationState::collecting || !finite(f.field_sensor_uT)) return;
  calib::CalibrationSample sample;
  sample.field_sensor = f.field_sensor_uT;
  sample.pitch_sensor_deg = f.pitch_sensor_deg;
  sample.roll_sensor_deg = f.roll_sensor_deg;
  sample.accel_sensor = f.accel_sensor_g;
  s_.samples.push_back(std::move(sample));
  tracker_.add(f.field_sensor_uT);
  s_.coverage = tracker_.status();

  const bool enough = s_.coverage.coverage_deg >= settings_.target_coverage_deg &&
                      s_.samples.size() >= settings_.min_samples;
  if (enough || s_.samples.size() >= settings_.max_samples) finish_collecting(now, out);
}

void CalibrationSession::finish_collecting(SessionClock::time_point now, SessionActions& out) {
  end_collection(out);
  StartCompute compute;
  compute.session_id = s_.session_id;
  compute.samples = std::move(s_.samples);
  compute.options = settings_.estimator;
  s_.samples.clear();
  out.emplace_back(std::move(compute));
  enter(CalibrationState::computing, can::Reason::none, now, out);
}

void CalibrationSession::end_collection(SessionActions& out) {
  if (s_.sensor_mode_switched) {
    s_.sensor_mode_switched = false;
    out.emplace_back(SwitchSensorMode{SensorMode::attitude});
  }
}

void CalibrationSession::fail(can::Reason reason, SessionClock::time_point now,
                              SessionActions& out) {
  end_collection(out);
  s_.samples.clear();
  enter(CalibrationState::failed, reason, now, out);
}

void CalibrationSession::on(const ComputeDone& d, SessionClock::time_point now,
                            SessionActions& out) {
  if (s_.state != CalibrationState::computing || d.session_id != s_.session_id) return;
  s_.result = d.result;
  const can::Reason reason = first_wire_reason(d.result.reasons);
  if (d.result.quality == calib::Quality::rejected) {
    enter(CalibrationState::failed, reason, now, out);
  } else {
    enter(CalibrationState::ready, reason, now, out);
  }
  out.emplace_back(result_report());
}

// ---- durable operations -------------------------------------------------------------------

void CalibrationSession::on(const CommitDone& d, SessionClock::time_point now,
                            SessionActions& out) {
  const StoreOperation op = s_.store_operation;
  if ((op != StoreOperation::committing && op != StoreOperation::adopting) || !s_.writing) return;
  s_.store_operation = StoreOperation::none;
  s_.previous_available = d.previous_available;
  CalibrationRecord record = std::move(*s_.writing);
  s_.writing.reset();
  if (!d.ok) {
    // A swing's result stays Ready: it can be committed again once the storage problem is
    // fixed. An adoption leaves what is applied as it was (the monitor still has its estimate).
    enter(op == StoreOperation::committing ? CalibrationState::ready : s_.state,
          can::Reason::storage_failed, now, out);
    return;
  }
  // The monitor's estimate was made against the calibration now replaced: it starts again.
  s_.monitor.reset();
  s_.active = record;
  s_.result.reset();
  out.emplace_back(ApplyCalibration{std::move(record)});
  enter(CalibrationState::committed, can::Reason::none, now, out);
  out.emplace_back(result_report());
}

void CalibrationSession::on(const RevertDone& d, SessionClock::time_point now,
                            SessionActions& out) {
  if (s_.store_operation != StoreOperation::reverting) return;
  s_.store_operation = StoreOperation::none;
  s_.previous_available = d.previous_available;
  if (!d.restored) {
    enter(s_.state, can::Reason::storage_failed, now, out);
    return;
  }
  s_.active = *d.restored;
  s_.result.reset();
  s_.monitor.reset();  // as on a commit: the monitor starts again against the restored one
  out.emplace_back(ApplyCalibration{*d.restored});
  enter(CalibrationState::committed, can::Reason::none, now, out);
  out.emplace_back(result_report());
}

// ---- sensor and time ----------------------------------------------------------------------

void CalibrationSession::on(const SensorStateChanged& e, SessionClock::time_point now,
                            SessionActions& out) {
  s_.sensor_state = e.state;
  if (e.state == can::SensorState::disconnected && s_.state == CalibrationState::collecting) {
    fail(can::Reason::sensor_lost, now, out);
  }
}

void CalibrationSession::on(const SensorOutputChanged& e, SessionClock::time_point,
                            SessionActions&) {
  s_.sensor_output = e.output;
}

void CalibrationSession::on(const Tick&, SessionClock::time_point now, SessionActions& out) {
  if (now < s_.next_status_due) return;
  out.emplace_back(status());
  s_.next_status_due += status_period();
  if (s_.next_status_due <= now) s_.next_status_due = now + status_period();
}

void CalibrationSession::on(const MonitorEstimateChanged& e, SessionClock::time_point,
                            SessionActions&) {
  s_.monitor = e.estimate;
}

SessionClock::duration CalibrationSession::status_period() const noexcept {
  return calibration_running(s_.state) ? settings_.status_period_active
                                       : settings_.status_period_idle;
}

void CalibrationSession::enter(CalibrationState state, can::Reason reason,
                               SessionClock::time_point now, SessionActions& out) {
  s_.state = state;
  s_.reason = reason;
  publish_status(now, out);
}

void CalibrationSession::publish_status(SessionClock::time_point now, SessionActions& out) {
  out.emplace_back(status());
  s_.next_status_due = now + status_period();
}

}  // namespace cgw::gateway
