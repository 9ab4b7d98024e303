#include "gateway/gateway_app.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <utility>

#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>

#include "calib/estimate.hpp"
#include "can/j1939/j1939_transport.hpp"
#include "can/protocol_enum_names.hpp"
#include "can/socket_can_transport.hpp"
#include "gateway/calibration/calibration_session.hpp"
#include "gateway/config/settings_from_config.hpp"
#include "gateway/logging/counter_summary.hpp"
#include "gateway/persistence/address_store.hpp"
#include "gateway/persistence/atomic_file.hpp"
#include "gateway/persistence/calibration_store.hpp"
#include "gateway/pipeline/field_preference.hpp"
#include "gateway/pipeline/integrity_log_text.hpp"
#include "gateway/pipeline/integrity_monitor.hpp"
#include "gateway/pipeline/output_messages.hpp"
#include "gateway/pipeline/reader_settings.hpp"
#include "gateway/pipeline/sample_processor.hpp"
#include "gateway/pipeline/sensor_mode_keeper.hpp"
#include "gateway/profiles/command_budget.hpp"
#include "gateway/profiles/make_profile.hpp"
#include "gateway/serial/serial_reader.hpp"

namespace cgw::gateway {

namespace {

using namespace std::chrono_literals;
using Clock = serial::Clock;

}  // namespace

class GatewayApp::Impl : public std::enable_shared_from_this<Impl> {
 public:
  Impl(boost::asio::io_context& io, GatewayConfig config, std::shared_ptr<spdlog::logger> log)
      : io_(io),
        config_(std::move(config)),
        log_(std::move(log)),
        identity_(sensor_identity(config_)),
        store_(config_.calibration.file),
        processor_(
            HeadingSettings{config_.output.heading_reference, config_.output.declination_deg}),
        started_(Clock::now()),
        address_file_(address_file_path(config_.calibration.file,
                                        profiles::kept_state_name(config_.can.profile))),
        profile_(profiles::make_profile(config_, profile_context(), started_)),
        budget_({config_.can.command_budget_per_s, config_.can.command_budget_burst}),
        tx_timer_(io),
        session_timer_(io),
        signals_(io, SIGINT, SIGTERM),
        worker_(1) {}

  void start() {
    const LoadResult loaded = store_.load(identity_);
    calibration_file_problem_ = loaded.problem;
    if (loaded.record) {
      log_->info("calibration: loaded {} (alpha {:.4f} deg, beta {:.4f} deg, {})",
                 store_.file().string(), rad2deg(loaded.record->misalignment.alpha_rad),
                 rad2deg(loaded.record->misalignment.beta_rad),
                 calib::to_string(loaded.record->quality));
      apply(*loaded.record);
    } else if (loaded.problem == LoadProblem::missing) {
      log_->info("calibration: no file at {}; output is uncompensated", store_.file().string());
    } else {
      log_->error("calibration: {} unusable ({}): {}; output is uncompensated",
                  store_.file().string(), to_string(loaded.problem), loaded.detail);
    }
    SessionStart start;
    start.active = loaded.record;
    start.previous_available = store_.load_previous(identity_).record.has_value();
    session_.emplace(session_settings(config_), std::move(start), Clock::now());

    auto self = shared_from_this();
    // Throws on misconfiguration: no CAN (or no J1939) in the kernel, no such interface.
    if (profile_->transport() == profiles::TransportKind::j1939) {
      can::j1939::J1939TransportConfig jc;
      jc.interface = config_.can.interface;
      jc.name = profile_->j1939_name();
      jc.pgns = profile_->j1939_receive_pgns();
      j1939_.emplace(io_.get_executor(), jc,
                     [self](const can::j1939::J1939Message& m) { self->on_j1939(m); });
      j1939_->start();
    } else {
      can::TransportConfig tc;
      tc.interface = config_.can.interface;
      tc.filters = profile_->receive_filters();
      can_.emplace(
          io_.get_executor(), tc, [self](const can::ReceivedFrame& f) { self->on_frame(f); },
          [self](can::BusState s) { self->on_bus_state(s); });
      can_->start();
      log_bus_state_source();
    }

    serial::ReaderCallbacks cb;
    cb.on_sample = [self](const serial::CompassSample& s) { self->on_sample(s); };
    cb.on_state = [self](const serial::LinkStateChange& c) { self->on_link(c); };
    cb.on_rejected = [self](serial::RejectReason r, std::string_view line) {
      self->log_->debug("serial: rejected ({}): {:.80}", serial::to_string(r), line);
    };
    cb.on_heading_source = [self](const serial::HeadingSourceEvent& e) {
      self->log_->info("serial: {}", serial::describe(e));
    };
    reader_.emplace(io_, reader_config(config_), std::move(cb));
    reader_->start();

    signals_.async_wait([self](boost::system::error_code ec, int sig) {
      if (!ec) {
        self->log_->info("signal {}: shutting down", sig);
        self->request_shutdown();
      }
    });
    log_->info("compass-gateway: serial {} ({} at {} baud), CAN {}: {}", config_.serial.device,
               serial::protocol_name(config_.serial.protocol), config_.serial.baud,
               config_.can.interface, profile_->describe());
    {
      profiles::ProfileOutput out;
      const auto now = Clock::now();
      profile_->start(now, out);
      perform(out, now);
    }
    arm_tx();
    run_session(Tick{});
  }

  void request_shutdown() {
    shutdown_requested_ = true;
    if (durable_ops_in_flight_ > 0) {
      log_->info("shutdown: waiting for the calibration write to complete");
      return;  // finish_shutdown() runs when the write completes
    }
    finish_shutdown();
  }

 private:
  static double rad2deg(double r) { return r * 57.29577951308232; }

  profiles::ProfileContext profile_context() const {
    profiles::ProfileContext c;
    if (!profiles::kept_state_name(config_.can.profile).empty()) {
      c.kept_address = load_address(address_file_);
    }
    // A NAME's default unique number: this machine and this compass, the same after a restart.
    const FileRead id = read_small_file("/etc/machine-id", 128);
    c.stable_identity =
        (id.status == FileRead::Status::ok ? id.bytes : std::string("no-machine-id")) + ":" +
        (config_.serial.sensor_id.empty() ? config_.serial.device : config_.serial.sensor_id);
    return c;
  }

  void apply(const CalibrationRecord& record) {
    processor_.set_calibration(to_committed(record, config_.output.iron_correction),
                               config_.output.compensation);
    integrity_.set_reference(integrity_reference(record));
    if (!integrity_.report().reference_known) {
      log_->info(
          "integrity: the calibration holds no swing geometry (written before the integrity "
          "monitors); mount and disturbance monitoring start with the next calibration");
    }
  }

  // The monitors' verdict on this sample goes into its outputs: a disturbed field degrades the
  // heading published from this very sample.
  IntegrityChanges run_integrity(const serial::CompassSample& s, CarrierOutputs& out) {
    const IntegrityChanges changes = integrity_.on_sample(s);
    const IntegrityReport& report = integrity_.report();
    if (report.reference_known && report.samples > 0) {
      out.field_disturbed = report.disturbance.disturbed;
      out.heading_sigma_deg = report.disturbance.heading_sigma_deg;
    }
    if ((changes.block_completed || changes.mount_state) && session_) {
      run_session(MonitorEstimateChanged{monitor_candidate(report)});
    }
    if (!changes.any() || !integrity_.reference()) return changes;
    for (const LogLine& l : integrity_log_lines(changes, report, *integrity_.reference())) {
      if (l.severity == LogSeverity::warning) {
        log_->warn("{}", l.text);
      } else {
        log_->info("{}", l.text);
      }
    }
    return changes;
  }

  // --- inputs ------------------------------------------------------------------------------
  void on_sample(const serial::CompassSample& s) {
    const SensorOutput kind = output_of(s);
    if (auto w = mode_keeper_.on_sample(kind)) write_mode(*w);
    // Attitude and field sentences from one device (HMR3000 HPR + XDR): field wins.
    if (!field_preference_.accept(kind, s.arrival)) return;
    CarrierOutputs out = processor_.process(s);
    const IntegrityChanges changes = run_integrity(s, out);
    sensor_state_.on_sample(out.device_alarm);
    latest_ = out;
    // On-sample profiles send this sample's frames now; `now` is the sample's own time (one
    // clock read per line, by the reader). The output buffers are reused: no allocation per
    // line once they have grown.
    sample_out_.clear();
    profile_->on_sample(out, out.sample_time, sample_out_);
    if (changes.any())
      profile_->on_integrity(integrity_.report(), changes, out.sample_time, sample_out_);
    perform(sample_out_, out.sample_time);
    if (profile_->next_wakeup() < tx_armed_at_) arm_tx();  // a held sample, due earlier
    if (kind != SensorOutput::unknown && kind != sensor_output_) {
      sensor_output_ = kind;
      run_session(SensorOutputChanged{kind});
    }
    if (auto f = field_sample_of(s)) {
      if (session_ && calibration_running(session_->state().state)) run_session(*f);
    }
  }

  void on_link(const serial::LinkStateChange& c) {
    sensor_state_.on_link(c.state);
    if (c.state == serial::LinkState::disconnected) {
      log_->warn("serial: {} disconnected{}{}", config_.serial.device, c.cause ? ": " : "",
                 c.cause ? c.cause.message() : "");
    } else {
      log_->info("serial: {} {}", config_.serial.device, serial::to_string(c.state));
    }
    mode_keeper_.on_link(c.state);  // before the session, which may want a switch back now
    if (c.state == serial::LinkState::disconnected) {
      sensor_output_ = SensorOutput::unknown;
      field_preference_.reset();
    }
    run_session(SensorStateChanged{sensor_state(c.state, false)});
  }

  // A frame that asks for an answer first passes its sender's budget: over it, the frame costs
  // this check and a counter (summarised in the log), not a decode, an ack and a log line.
  void on_frame(const can::ReceivedFrame& rf) {
    const auto now = can_->receive_time();  // one clock reading per receive turn, not per frame
    if (const auto src = profile_->answer_source(rf); src && !budget_.admit(*src, now)) return;
    profiles::ProfileOutput out;
    profile_->on_frame(rf, now, out);
    perform(out, now);
  }

  void on_j1939(const can::j1939::J1939Message& m) {
    const auto now = Clock::now();
    if (const auto src = profile_->answer_source(m); src && !budget_.admit(*src, now)) return;
    profiles::ProfileOutput out;
    profile_->on_j1939(m, now, out);
    perform(out, now);
  }

  // Once at start: what BusState can be believed on this interface (issue 11, item 4).
  void log_bus_state_source() {
    const auto report = can_->interface_report();
    const std::string kind = report ? std::string(report->kind()) : std::string("unknown");
    if (can_->bus_state_source() == can::BusStateSource::interface) {
      log_->info("CAN {}: kind {}, bus state from the interface ({})", config_.can.interface, kind,
                 report && report->can_state ? can::can_state_name(*report->can_state) : "?");
    } else {
      log_->info(
          "CAN {}: kind {}, bus state from the link only (no controller state; error "
          "frames are counted, not believed)",
          config_.can.interface, kind);
    }
  }

  void on_bus_state(can::BusState s) {
    if (s == bus_state_) return;
    const auto level = s == can::BusState::active ? spdlog::level::info : spdlog::level::warn;
    log_->log(level, "CAN: bus state {} (was {})", can::wire_name(s), can::wire_name(bus_state_));
    bus_state_ = s;
  }

  // --- the session ---------------------------------------------------------------------------
  void run_session(const SessionEvent& e) {
    if (!session_) return;
    for (const SessionAction& a : session_->handle(e, Clock::now()))
      perform(a);
    arm_session_timer();
  }

  void arm_session_timer() {
    if (stopped_ || !session_) return;
    session_timer_.expires_at(session_->next_wakeup());
    auto self = shared_from_this();
    session_timer_.async_wait([self](boost::system::error_code ec) {
      if (!ec && !self->stopped_) self->run_session(Tick{});
    });
  }

  void perform(const SessionAction& action) {
    std::visit([this](const auto& a) { do_action(a); }, action);
  }

  void do_action(const SendAck& a) {
    if (a.result != can::CommandResult::ok) ++commands_rejected_;
    log_->debug("command: opcode {} seq {} -> result {}", a.opcode_raw ? *a.opcode_raw : 255,
                a.sequence ? *a.sequence : 255, static_cast<int>(a.result));
    profiles::ProfileOutput out;
    profile_->on_ack(a, out);
    perform(out, Clock::now());
  }

  void do_action(const PublishStatus& a) {
    profiles::ProfileOutput out;
    profile_->on_status(a, out);
    perform(out, Clock::now());
  }

  void do_action(const PublishResult& a) {
    profiles::ProfileOutput out;
    profile_->on_result(a, out);
    perform(out, Clock::now());
  }

  void do_action(const StartCompute& a) {
    log_->info("calibration: computing from {} samples", a.samples.size());
    auto self = shared_from_this();
    boost::asio::post(worker_, [self, a] {
      calib::CalibrationResult r = calib::estimate(a.samples, a.options);
      boost::asio::post(self->io_, [self, id = a.session_id, r = std::move(r)]() mutable {
        self->log_->info(
            "calibration: result alpha {:.4f} +- {:.4f} deg, beta {:.4f} +- {:.4f} deg, {}",
            rad2deg(r.misalignment.alpha_rad), rad2deg(r.sigma_alpha_rad),
            rad2deg(r.misalignment.beta_rad), rad2deg(r.sigma_beta_rad),
            calib::to_string(r.quality));
        self->run_session(ComputeDone{id, std::move(r)});
      });
    });
  }

  void do_action(const WriteCalibration& a) {
    ++durable_ops_in_flight_;
    auto self = shared_from_this();
    boost::asio::post(worker_, [self, record = a.record] {
      CommitOutcome o = self->store_.commit(record, std::chrono::system_clock::now());
      boost::asio::post(self->io_, [self, o = std::move(o)] {
        --self->durable_ops_in_flight_;
        if (o.ok()) {
          self->log_->info("calibration: committed to {}", self->store_.file().string());
          self->calibration_file_problem_ = LoadProblem::none;
        } else {
          self->log_->error("calibration: commit failed: {}", o.error);
        }
        self->run_session(CommitDone{o.ok(), o.previous_available});
        if (self->shutdown_requested_ && self->durable_ops_in_flight_ == 0) {
          self->finish_shutdown();
        }
      });
    });
  }

  void do_action(const ApplyCalibration& a) { apply(a.record); }

  void do_action(const RestorePrevious&) {
    ++durable_ops_in_flight_;
    auto self = shared_from_this();
    boost::asio::post(worker_, [self] {
      RevertOutcome o = self->store_.revert(self->identity_);
      boost::asio::post(self->io_, [self, o = std::move(o)] {
        --self->durable_ops_in_flight_;
        if (o.ok()) {
          self->log_->info("calibration: reverted to the previous calibration");
          self->calibration_file_problem_ = LoadProblem::none;
        } else {
          self->log_->error("calibration: revert failed: {}", o.error);
        }
        self->run_session(RevertDone{o.restored, o.previous_available});
        if (self->shutdown_requested_ && self->durable_ops_in_flight_ == 0) {
          self->finish_shutdown();
        }
      });
    });
  }

  void do_action(const SwitchSensorMode& a) {
    if (auto w = mode_keeper_.want(a.to)) {
      write_mode(*w);
    } else {
      log_->info("serial: the compass is to be switched to {} once it streams again",
                 a.to == SensorMode::field ? "*M" : "*H");
    }
  }

  void write_mode(const SensorModeKeeper::Write& w) {
    // HMR3300: most commands need streaming stopped; *S toggles it (docs/serial-input.md).
    const char* mode = w.mode == SensorMode::field ? "*M" : "*H";
    log_->info("serial: switching the compass to {} ({})", mode,
               w.mode == SensorMode::field ? "for the calibration" : "after the calibration");
    // The gateway knows the field lines will stop: the attitude lines that follow are used at
    // once instead of being held back by the field preference window.
    if (w.mode == SensorMode::attitude) field_preference_.field_output_ending();
    auto failed = std::make_shared<bool>(false);
    auto self = shared_from_this();
    reader_->send_command("*S", [failed](bool ok) { *failed = *failed || !ok; });
    reader_->send_command(mode, [failed](bool ok) { *failed = *failed || !ok; });
    reader_->send_command("*S", [self, failed, ticket = w.ticket](bool ok) {
      const bool written = ok && !*failed;
      if (self->stopped_) return;
      if (!written) {
        self->log_->warn(
            "serial: the mode switch was not written; owed until the compass streams again");
      }
      if (auto next = self->mode_keeper_.on_written(ticket, written)) self->write_mode(*next);
    });
  }

  void do_action(const ApplyDeclination& a) { processor_.set_declination(a.declination_deg); }

  // --- the profile ---------------------------------------------------------------------------
  // Performs what the profile asked for: frames, session events (commands from the bus), an
  // address to keep across restarts, log lines.
  // `now` is the caller's clock reading (for a sample, its read's): the frames go to the socket
  // in one batch without another clock read.
  void perform(profiles::ProfileOutput& out, Clock::time_point now) {
    if (can_) can_->send(out.frames, now);
    if (j1939_) {
      for (std::uint8_t address : out.j1939_claims)
        j1939_->claim(address);
      for (const can::j1939::J1939Message& m : out.j1939_messages)
        j1939_->send(m);
    }
    for (const std::string& line : out.log_info)
      log_->info("{}", line);
    if (out.persist_address) persist_address(*out.persist_address);
    for (const SessionEvent& e : out.session_events)
      run_session(e);
  }

  void persist_address(std::uint8_t address) {
    auto self = shared_from_this();
    boost::asio::post(worker_, [self, address] {
      const std::string error = store_address(self->address_file_, address);
      if (!error.empty()) {
        boost::asio::post(self->io_, [self, error] {
          self->log_->error("network: cannot keep the claimed address: {}", error);
        });
      }
    });
  }

  // The one timer of the profile. A wakeup that moved later (on-sample liveness after each
  // sample) is not re-armed: the timer fires at the old time, finds nothing due and re-arms,
  // which costs a wakeup per period rather than a timer syscall per sample.
  void arm_tx() {
    if (stopped_) return;
    tx_armed_at_ = profile_->next_wakeup();
    tx_timer_.expires_at(tx_armed_at_);
    auto self = shared_from_this();
    tx_timer_.async_wait([self](boost::system::error_code ec) {
      if (ec || self->stopped_) return;
      profiles::ProfileOutput out;
      const auto now = Clock::now();
      const profiles::GatewaySnapshot g = self->snapshot();
      self->profile_->on_tick(g, now, out);
      self->perform(out, now);
      self->log_summaries(g, now);
      self->arm_tx();
    });
  }

  profiles::GatewaySnapshot snapshot() const {
    const serial::ReaderCounters rc = reader_->counters();
    profiles::GatewaySnapshot g;
    g.latest = &latest_;
    g.integrity = &integrity_.report();
    g.sensor_state = sensor_state_.state();
    g.bus_state = bus_state_;
    g.calibration_file = calibration_file_state();
    g.declination_east_deg = processor_.settings().declination_east_deg;
    g.uptime = std::chrono::duration_cast<std::chrono::seconds>(Clock::now() - started_);
    g.serial_lines_accepted = rc.lines_accepted;
    g.serial_lines_rejected = rc.rejected_total();
    // J1939: messages refused because our address was just lost are not transmission faults
    // (they are the address move), so only real drops count.
    g.can_frames_dropped = can_ ? can_->counters().frames_not_sent() : j1939_->counters().dropped;
    if (session_ && session_->state().active) {
      const CalibrationRecord& a = *session_->state().active;
      g.calibration_active = true;
      g.calibration_poor = a.quality == calib::Quality::poor;
      if (a.committed_at) {
        g.calibration_age = std::chrono::duration_cast<std::chrono::seconds>(
            std::chrono::system_clock::now() - *a.committed_at);
      }
    }
    g.commands_rejected = commands_rejected_;
    g.commands_dropped_budget = budget_.dropped();
    g.can_rx_dropped_kernel = can_ ? can_->counters().rx_queue_overflow_drops
                                   : j1939_->counters().rx_queue_overflow_drops;
    return g;
  }

  void log_summaries(const profiles::GatewaySnapshot& g, Clock::time_point now) {
    SummaryCounters c;
    c.commands_rejected = g.commands_rejected;
    c.commands_dropped_budget = g.commands_dropped_budget;
    c.can_rx_dropped_kernel = g.can_rx_dropped_kernel;
    c.can_error_frames = can_ ? can_->counters().error_frames : 0;
    c.can_frames_dropped = g.can_frames_dropped;
    c.serial_lines_rejected = g.serial_lines_rejected;
    for (const std::string& line : summary_.due(c, now))
      log_->warn("{}", line);
  }

  can::CalibrationFileState calibration_file_state() const {
    switch (calibration_file_problem_) {
      case LoadProblem::none:
        return can::CalibrationFileState::ok;
      case LoadProblem::missing:
        return can::CalibrationFileState::missing;
      case LoadProblem::other_sensor:
        return can::CalibrationFileState::other_sensor;
      default:
        return can::CalibrationFileState::corrupt;
    }
  }

  void finish_shutdown() {
    if (stopped_) return;
    stopped_ = true;
    tx_timer_.cancel();
    session_timer_.cancel();
    signals_.cancel();
    if (reader_) reader_->stop();
    if (j1939_) {
      j1939_->drain(kShutdownDrainLimit, [self = shared_from_this()](std::size_t left) {
        if (left > 0) self->log_->warn("shutdown: {} J1939 message(s) not sent, dropped", left);
        self->close_down();
      });
      return;
    }
    if (!can_) return close_down();
    // Frames already queued (the ack and CalibrationStatus of a commit that has just completed)
    // get a bounded time to reach a congested bus before the socket closes.
    can_->drain(kShutdownDrainLimit, [self = shared_from_this()](std::size_t left) {
      if (left > 0) {
        self->log_->warn("shutdown: {} CAN frame(s) not sent within {} ms, dropped", left,
                         kShutdownDrainLimit.count());
      }
      self->close_down();
    });
  }

  void close_down() {
    if (can_) can_->stop();
    if (j1939_) j1939_->stop();
    worker_.join();
    log_->info("compass-gateway: stopped");
  }

  static constexpr std::chrono::milliseconds kShutdownDrainLimit{500};

  boost::asio::io_context& io_;
  GatewayConfig config_;
  std::shared_ptr<spdlog::logger> log_;
  SensorIdentity identity_;
  CalibrationStore store_;
  SampleProcessor processor_;
  IntegrityMonitor integrity_;
  Clock::time_point started_;
  std::filesystem::path address_file_;  // what a claiming profile keeps across restarts
  std::unique_ptr<profiles::NetworkProfile> profile_;
  profiles::CommandBudget budget_;
  profiles::ProfileOutput sample_out_;  // reused for every sample
  Clock::time_point tx_armed_at_ = Clock::time_point::max();
  CounterSummary summary_;
  std::optional<CarrierOutputs> latest_;
  boost::asio::steady_timer tx_timer_;
  boost::asio::steady_timer session_timer_;
  boost::asio::signal_set signals_;
  boost::asio::thread_pool worker_;
  std::optional<CalibrationSession> session_;
  std::optional<can::SocketCanTransport> can_;       // raw profiles
  std::optional<can::j1939::J1939Transport> j1939_;  // the J1939 profile
  std::optional<serial::SerialReader> reader_;

  SensorStateTracker sensor_state_;
  SensorOutput sensor_output_ = SensorOutput::unknown;
  SensorModeKeeper mode_keeper_;
  FieldPreference field_preference_;
  can::BusState bus_state_ = can::BusState::active;
  LoadProblem calibration_file_problem_ = LoadProblem::missing;
  std::uint64_t commands_rejected_ = 0;
  int durable_ops_in_flight_ = 0;
  bool shutdown_requested_ = false;
  bool stopped_ = false;
};

GatewayApp::GatewayApp(boost::asio::io_context& io, GatewayConfig config,
                       std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_shared<Impl>(io, std::move(config), std::move(log))) {}

GatewayApp::~GatewayApp() = default;

void GatewayApp::start() {
  impl_->start();
}
void GatewayApp::request_shutdown() {
  auto impl = impl_;
  impl->request_shutdown();
}

}  // namespace cgw::gateway
