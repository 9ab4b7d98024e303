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
#include "can/id_scheme.hpp"
#include "can/messages.hpp"
#include "can/socket_can_transport.hpp"
#include "gateway/core/calibration_session.hpp"
#include "gateway/core/calibration_store.hpp"
#include "gateway/core/settings_from_config.hpp"
#include "gateway/field_preference.hpp"
#include "gateway/output_messages.hpp"
#include "gateway/reader_settings.hpp"
#include "gateway/sample_processor.hpp"
#include "gateway/sensor_mode_keeper.hpp"
#include "gateway/serial/serial_reader.hpp"
#include "gateway/tx_schedule.hpp"

namespace cgw::gateway {

namespace {

using namespace std::chrono_literals;
using Clock = serial::Clock;

Clock::duration period_of(double hz) {
  if (!(hz > 0.0)) return Clock::duration::zero();
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
}

std::uint32_t saturating_delta(std::uint64_t now, std::uint64_t before) {
  const std::uint64_t d = now >= before ? now - before : 0;
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(d, 254));
}

}  // namespace

class GatewayApp::Impl : public std::enable_shared_from_this<Impl> {
 public:
  Impl(boost::asio::io_context& io, GatewayConfig config, std::shared_ptr<spdlog::logger> log)
      : io_(io),
        config_(std::move(config)),
        log_(std::move(log)),
        ids_(id_scheme(config_.can)),
        identity_(sensor_identity(config_)),
        store_(config_.calibration.file),
        processor_(
            HeadingSettings{config_.output.heading_reference, config_.output.declination_deg}),
        started_(Clock::now()),
        tx_(tx_table(), started_),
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
    can::TransportConfig tc;
    tc.interface = config_.can.interface;
    tc.filters = can::gateway_receive_filters(ids_);
    can_.emplace(
        io_.get_executor(), tc, [self](const can::ReceivedFrame& f) { self->on_frame(f); },
        [self](can::BusState s) { self->on_bus_state(s); });
    can_->start();  // throws on misconfiguration: no CAN in the kernel, no such interface

    serial::ReaderCallbacks cb;
    cb.on_sample = [self](const serial::CompassSample& s) { self->on_sample(s); };
    cb.on_state = [self](const serial::LinkStateChange& c) { self->on_link(c); };
    cb.on_rejected = [self](serial::RejectReason r, std::string_view line) {
      self->log_->debug("serial: rejected ({}): {:.80}", serial::to_string(r), line);
    };
    reader_.emplace(io_, reader_config(config_), std::move(cb));
    reader_->start();

    signals_.async_wait([self](boost::system::error_code ec, int sig) {
      if (!ec) {
        self->log_->info("signal {}: shutting down", sig);
        self->request_shutdown();
      }
    });
    log_->info("compass-gateway: serial {} ({} at {} baud), CAN {} node {} ({} IDs)",
               config_.serial.device, serial::protocol_name(config_.serial.protocol),
               config_.serial.baud, config_.can.interface, static_cast<int>(ids_.node_id),
               ids_.extended ? "29-bit" : "11-bit");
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

  std::vector<TxPeriod> tx_table() const {
    const RateSettings& r = config_.rates;
    return {
        {can::MessageKind::compass_heading, period_of(r.compass_heading_hz), true},
        {can::MessageKind::compass_field, period_of(r.compass_field_hz), true},
        {can::MessageKind::compass_field_raw, period_of(r.compass_field_raw_hz),
         config_.output.raw_field},
        {can::MessageKind::gateway_health, period_of(r.gateway_health_hz), true},
    };
  }

  void apply(const CalibrationRecord& record) {
    processor_.set_calibration(to_committed(record, config_.output.iron_correction),
                               config_.output.compensation);
  }

  // --- inputs ------------------------------------------------------------------------------
  void on_sample(const serial::CompassSample& s) {
    const SensorOutput kind = output_of(s);
    if (auto w = mode_keeper_.on_sample(kind)) write_mode(*w);
    // Attitude and field sentences from one device (HMR3000 HPR + XDR): field wins.
    if (!field_preference_.accept(kind, s.arrival)) return;
    const CarrierOutputs out = processor_.process(s);
    device_alarm_ = out.device_alarm;
    outputs_.update(out);
    if (kind != SensorOutput::unknown && kind != sensor_output_) {
      sensor_output_ = kind;
      run_session(SensorOutputChanged{kind});
    }
    if (auto f = field_sample_of(s)) {
      if (session_ && calibration_running(session_->state().state)) run_session(*f);
    }
  }

  void on_link(const serial::LinkStateChange& c) {
    link_ = c.state;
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
    run_session(SensorStateChanged{sensor_state(link_, false)});
  }

  void on_frame(const can::ReceivedFrame& rf) {
    const can::CommandDecode d = can::decode_gateway_command(rf.frame, ids_);
    if (!d.is_command()) return;
    if (d.malformed()) {
      MalformedCommand m;
      if (d.command.opcode) m.opcode_raw = static_cast<std::uint8_t>(*d.command.opcode);
      m.sequence = d.command.sequence;
      run_session(m);
      return;
    }
    Command c;
    c.opcode = d.command.opcode.value_or(static_cast<can::Opcode>(255));
    c.sequence = d.command.sequence.value_or(0);
    c.argument = d.command.argument.value_or(0);
    run_session(c);
  }

  void on_bus_state(can::BusState s) {
    if (s != bus_state_) log_->warn("CAN: bus state {}", static_cast<int>(s));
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
    can::GatewayCommandAckMsg m;
    if (a.opcode_raw) m.opcode = static_cast<can::Opcode>(*a.opcode_raw);
    m.sequence = a.sequence;
    m.result = a.result;
    if (a.result != can::CommandResult::ok) ++commands_rejected_;
    log_->info("command: opcode {} seq {} -> result {}", a.opcode_raw ? *a.opcode_raw : 255,
               a.sequence ? *a.sequence : 255, static_cast<int>(a.result));
    send(can::encode(m, ids_), can::TxClass::must_deliver);
  }

  void do_action(const PublishStatus& a) {
    can::CalibrationStatusMsg m;
    m.state = a.state;
    m.progress_pct = a.progress_pct;
    m.coverage_deg = a.coverage_deg;
    m.samples = a.samples;
    m.reason = a.reason;
    send(can::encode(m, ids_), can::TxClass::periodic);
  }

  void do_action(const PublishResult& a) {
    can::CalibrationResultMsg m;
    if (a.report) {
      m.alpha_deg = a.report->alpha_deg;
      m.beta_deg = a.report->beta_deg;
      m.sigma_alpha_deg = a.report->sigma_alpha_deg;
      m.sigma_beta_deg = a.report->sigma_beta_deg;
      m.quality = a.report->quality;
      m.active = a.report->active;
    }
    send(can::encode(m, ids_), can::TxClass::must_deliver);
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

  // --- transmission ----------------------------------------------------------------------------
  void send(const can_frame& f, can::TxClass cls) {
    if (can_) can_->send(f, cls);
  }

  void arm_tx() {
    if (stopped_) return;
    tx_timer_.expires_at(tx_.next_deadline());
    auto self = shared_from_this();
    tx_timer_.async_wait([self](boost::system::error_code ec) {
      if (ec || self->stopped_) return;
      for (can::MessageKind k : self->tx_.due(Clock::now()))
        self->send_periodic(k);
      self->arm_tx();
    });
  }

  void send_periodic(can::MessageKind k) {
    const can::SensorState state = sensor_state(link_, device_alarm_);
    switch (k) {
      case can::MessageKind::compass_heading:
        send(can::encode(outputs_.heading(state), ids_), can::TxClass::periodic);
        break;
      case can::MessageKind::compass_field:
        send(can::encode(outputs_.field(), ids_), can::TxClass::periodic);
        break;
      case can::MessageKind::compass_field_raw:
        send(can::encode(outputs_.field_raw(), ids_), can::TxClass::periodic);
        break;
      case can::MessageKind::gateway_health:
        send_health(state);
        break;
      default:
        break;
    }
  }

  void send_health(can::SensorState state) {
    const serial::ReaderCounters rc = reader_->counters();
    const can::TransportCounters tc = can_->counters();
    can::GatewayHealthMsg m;
    m.uptime_s = static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::seconds>(Clock::now() - started_).count());
    m.sensor_state = state;
    m.bus_state = bus_state_;
    m.serial_lines_accepted = saturating_delta(rc.lines_accepted, health_base_.lines_accepted);
    m.serial_lines_rejected = saturating_delta(rc.rejected_total(), health_base_.lines_rejected);
    m.can_frames_dropped = saturating_delta(tc.frames_not_sent(), health_base_.frames_dropped);
    m.commands_rejected = saturating_delta(commands_rejected_, health_base_.commands_rejected);
    m.calibration_file = calibration_file_state();
    health_base_ = {rc.lines_accepted, rc.rejected_total(), tc.frames_not_sent(),
                    commands_rejected_};
    send(can::encode(m, ids_), can::TxClass::periodic);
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
    worker_.join();
    log_->info("compass-gateway: stopped");
  }

  static constexpr std::chrono::milliseconds kShutdownDrainLimit{500};

  boost::asio::io_context& io_;
  GatewayConfig config_;
  std::shared_ptr<spdlog::logger> log_;
  can::IdScheme ids_;
  SensorIdentity identity_;
  CalibrationStore store_;
  SampleProcessor processor_;
  Clock::time_point started_;
  TxSchedule tx_;
  OutputMessages outputs_;
  boost::asio::steady_timer tx_timer_;
  boost::asio::steady_timer session_timer_;
  boost::asio::signal_set signals_;
  boost::asio::thread_pool worker_;
  std::optional<CalibrationSession> session_;
  std::optional<can::SocketCanTransport> can_;
  std::optional<serial::SerialReader> reader_;

  serial::LinkState link_ = serial::LinkState::disconnected;
  bool device_alarm_ = false;
  SensorOutput sensor_output_ = SensorOutput::unknown;
  SensorModeKeeper mode_keeper_;
  FieldPreference field_preference_;
  can::BusState bus_state_ = can::BusState::active;
  LoadProblem calibration_file_problem_ = LoadProblem::missing;
  std::uint64_t commands_rejected_ = 0;
  struct HealthBase {
    std::uint64_t lines_accepted = 0, lines_rejected = 0, frames_dropped = 0, commands_rejected = 0;
  } health_base_;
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
