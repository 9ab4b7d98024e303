#include "tools/compass-sim/sim_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <poll.h>
#include <thread>

#include "calib/units.hpp"
#include "tools/compass-sim/pty_device.hpp"
#include "tools/compass-sim/truth_writer.hpp"

namespace cgw::sim {
namespace {

using calib::kRadPerDeg;

using WallClock = std::chrono::steady_clock;

class Simulation {
 public:
  Simulation(const SimConfig& c, const std::atomic<bool>& stop, std::ostream& out,
             std::ostream& log)
      : cfg_(c),
        stop_(stop),
        out_(out),
        log_(log),
        script_(MotionScript::parse(c.script, c.initial)),
        model_(c.field, c.mounting, c.errors, c.seed),
        device_(c.protocol, c.hmr_mode,
                c.sentences.empty() ? default_sentences(c.protocol) : c.sentences),
        faults_(c.faults, c.seed) {
    if (c.truth_path) truth_ = std::make_unique<TruthWriter>(*c.truth_path);
    disconnects_ = c.disconnect_after_s;
    std::sort(disconnects_.begin(), disconnects_.end(), std::greater<>());  // pop from the back
  }

  int run() {
    open_pty();
    if (cfg_.start_on_open) {
      while (!stop_ && !pty_->reader_attached())
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      say("reader attached: simulated time starts");
    }
    origin_ = WallClock::now();
    const double period = 1.0 / cfg_.rate_hz;
    while (!stop_) {
      const double t = sim_time();
      if (cfg_.duration_s && t >= *cfg_.duration_s) break;
      if (!disconnects_.empty() && t >= disconnects_.back()) {
        disconnects_.pop_back();
        disconnect(t);
        continue;
      }
      serve_commands(t);
      while (!stop_ && next_tick_s_ <= sim_time()) {
        emit_epoch(next_tick_s_, period);
        ++tick_;
        next_tick_s_ = static_cast<double>(tick_) * period;
      }
      wait_until(next_tick_s_);
    }
    say("stopping");
    return 0;
  }

 private:
  double sim_time() const {
    return std::chrono::duration<double>(WallClock::now() - origin_).count() * cfg_.time_scale;
  }

  void say(const std::string& what) { log_ << "compass-sim: " << what << '\n' << std::flush; }

  void open_pty() {
    pty_ = std::make_unique<PtyDevice>(cfg_.link);
    out_ << pty_->slave_path() << std::endl;  // flushed: tests wait for this line
    banner_pending_ = cfg_.banner && cfg_.protocol == serial::Protocol::hmr3300;
    say("pty " + pty_->slave_path() + (cfg_.link ? " linked at " + *cfg_.link : ""));
  }

  void disconnect(double t) {
    say("disconnect at t=" + fixed(t, 2) + " s for " + fixed(cfg_.disconnect_pause_s, 2) + " s");
    pty_.reset();
    const double until = t + cfg_.disconnect_pause_s;
    while (!stop_ && sim_time() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    // No lines while away: the motion goes on, the skipped ticks are not sent.
    const double period = 1.0 / cfg_.rate_hz;
    tick_ = static_cast<std::uint64_t>(std::ceil(sim_time() / period));
    next_tick_s_ = static_cast<double>(tick_) * period;
    if (!stop_) open_pty();
  }

  void wait_until(double sim_t) {
    const double ahead_s = (sim_t - sim_time()) / cfg_.time_scale;
    const int ms = static_cast<int>(std::clamp(std::ceil(ahead_s * 1000.0), 0.0, 20.0));
    pollfd p{pty_->fd(), POLLIN, 0};
    if (::poll(&p, 1, ms) > 0 && (p.revents & POLLHUP) != 0) {
      // No reader: poll returns at once. Sleep instead of spinning.
      std::this_thread::sleep_for(std::chrono::milliseconds(std::max(ms, 1)));
    }
  }

  void serve_commands(double t) {
    commands_ += pty_->read_available();
    std::size_t end;
    while ((end = commands_.find_first_of("\r\n")) != std::string::npos) {
      const std::string line = commands_.substr(0, end);
      commands_.erase(0, end + 1);
      if (line.empty()) continue;
      const CommandResult r = device_.handle_command(line);
      if (!r.note.empty()) say(r.note);
      for (const std::string& reply : r.replies)
        send_raw(reply + "\r\n");
      if (!r.answer.empty()) {
        const TruthState truth = truth_at(t);
        const DeviceReading reading = model_.read(truth);
        for (Sentence s : r.answer)
          send_line(t, s, truth, reading);
      }
    }
    if (commands_.size() > 1024) commands_.clear();  // a host sending garbage without line ends
  }

  // The script's remounts take effect in the model when their time comes.
  TruthState truth_at(double t) {
    if (const MountChange* m = script_.mount_at(t); m != nullptr && m != applied_mount_) {
      model_.set_tilt_misalignment({m->alpha_deg * kRadPerDeg, m->beta_deg * kRadPerDeg});
      say("remount at t=" + fixed(t, 2) + " s: alpha " + fixed(m->alpha_deg, 3) + ", beta " +
          fixed(m->beta_deg, 3) + " deg");
      applied_mount_ = m;
    }
    return model_.truth(script_.at(t), script_.disturbance_nav_uT(t));
  }

  void emit_epoch(double t, double period) {
    const TruthState truth = truth_at(t);
    const DeviceReading reading = model_.read(truth);  // noise drawn every tick: seed-stable
    const std::vector<Sentence> sentences = device_.streaming_sentences();
    if (faults_.in_dropout(t) || sentences.empty()) return;
    if (banner_pending_ && pty_->reader_attached()) {
      send_raw("HMR3300 compass-sim V1.0\r\n");
      banner_pending_ = false;
    }
    send_raw(faults_.garbage(period));
    for (Sentence s : sentences) {
      if (faults_.drop_line()) continue;
      send_line(t, s, truth, reading);
    }
  }

  void send_raw(const std::string& bytes) {
    if (!bytes.empty()) pty_->write_all(bytes);
  }

  void send_line(double t, Sentence s, const TruthState& truth, const DeviceReading& reading) {
    std::string line = format_sentence(s, reading, cfg_.format);
    faults_.corrupt_checksum(line);
    if (!pty_->write_all(line + "\r\n")) return;
    if (truth_) truth_->row(t, to_string(s), truth, line);
    if (cfg_.verbose) say("sent " + line);
  }

  const SimConfig& cfg_;
  const std::atomic<bool>& stop_;
  std::ostream& out_;
  std::ostream& log_;
  MotionScript script_;
  SensorModel model_;
  DeviceEmulator device_;
  FaultInjector faults_;
  std::unique_ptr<TruthWriter> truth_;
  std::unique_ptr<PtyDevice> pty_;
  std::vector<double> disconnects_;
  WallClock::time_point origin_;
  std::uint64_t tick_ = 0;
  double next_tick_s_ = 0.0;
  std::string commands_;
  bool banner_pending_ = false;
  const MountChange* applied_mount_ = nullptr;
};

}  // namespace

int run_simulator(const SimConfig& config, const std::atomic<bool>& stop, std::ostream& out,
                  std::ostream& log) {
  Simulation sim(config, stop, out, log);
  return sim.run();
}

}  // namespace cgw::sim
