#include "gateway/serial/serial_reader.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <deque>
#include <optional>
#include <stdexcept>
#include <termios.h>
#include <type_traits>
#include <utility>
#include <variant>

#include <boost/asio/buffer.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>

#include "gateway/serial/device_path_watch.hpp"

namespace cgw::serial {
namespace asio = boost::asio;

bool is_supported_baud_rate(unsigned baud) noexcept {
  constexpr std::array<unsigned, 7> rates{2400, 4800, 9600, 19200, 38400, 57600, 115200};
  return std::find(rates.begin(), rates.end(), baud) != rates.end();
}

void validate(const ReaderConfig& config) {
  if (config.device_path.empty()) throw std::invalid_argument("serial: no device path");
  if (!is_supported_baud_rate(config.baud_rate)) {
    throw std::invalid_argument("serial: unsupported baud rate " +
                                std::to_string(config.baud_rate) +
                                " (2400, 4800, 9600, 19200, 38400, 57600, 115200)");
  }
  if (config.max_line_length == 0 || config.max_line_length > kMaxLineLength) {
    throw std::invalid_argument("serial: line length cap must be 1.." +
                                std::to_string(kMaxLineLength));
  }
  const auto& t = config.timing;
  if (t.backoff.initial.count() <= 0 || t.backoff.max < t.backoff.initial) {
    throw std::invalid_argument("serial: backoff needs 0 < initial <= max");
  }
  if (t.no_data_timeout.count() <= 0) {
    throw std::invalid_argument("serial: no_data timeout must be positive");
  }
  for (const std::string& cmd : config.init_sequence) {
    if (cmd.find_first_of("\r\n") != std::string::npos) {
      throw std::invalid_argument("serial: init command contains a line end: " + cmd);
    }
  }
}

namespace {

// Counters written on the io thread and read from any thread.
struct AtomicCounters {
  std::atomic<std::uint64_t> bytes_received{0}, lines_accepted{0}, device_messages{0}, connects{0},
      reconnects{0}, disconnects{0}, open_failures{0}, no_data_events{0}, commands_written{0},
      commands_failed{0};
  std::array<std::atomic<std::uint64_t>, kRejectReasonCount> rejected{};

  static void bump(std::atomic<std::uint64_t>& c) { c.fetch_add(1, std::memory_order_relaxed); }

  ReaderCounters snapshot() const noexcept {
    const auto get = [](const std::atomic<std::uint64_t>& c) {
      return c.load(std::memory_order_relaxed);
    };
    ReaderCounters s;
    s.bytes_received = get(bytes_received);
    s.lines_accepted = get(lines_accepted);
    s.device_messages = get(device_messages);
    s.connects = get(connects);
    s.reconnects = get(reconnects);
    s.disconnects = get(disconnects);
    s.open_failures = get(open_failures);
    s.no_data_events = get(no_data_events);
    s.commands_written = get(commands_written);
    s.commands_failed = get(commands_failed);
    for (std::size_t i = 0; i < rejected.size(); ++i)
      s.rejected[i] = get(rejected[i]);
    return s;
  }
};

std::error_code to_std(const boost::system::error_code& ec) {
  return std::error_code(ec.value(), std::system_category());
}

}  // namespace

struct SerialReader::Impl : std::enable_shared_from_this<Impl> {
  struct PendingWrite {
    std::string bytes;
    std::function<void(bool)> done;
    bool finished = false;  // done() called and counted
  };

  Impl(asio::io_context& io_, ReaderConfig cfg, ReaderCallbacks cb_, ClockFn clock_)
      : io(io_),
        config(std::move(cfg)),
        cb(std::move(cb_)),
        clock(clock_ ? std::move(clock_) : ClockFn(&Clock::now)),
        port(io_),
        wake_timer(io_),
        init_timer(io_),
        machine(config.timing),
        framer(config.max_line_length),
        heading_lock(config.heading_source) {}

  // ---- the state machine loop -----------------------------------------------------------

  void feed(LinkEvent event) { feed(event, clock()); }
  void feed(LinkEvent event, Clock::time_point now) {
    apply(machine.handle(event, now));
    rearm();
  }

  void apply(const LinkActions& a) {
    if (a.close_port) close_port();
    if (a.notify) notify(*a.notify);
    if (a.send_init && !config.init_sequence.empty()) send_init(0, generation);
    if (a.open_port) open_port();  // last: it feeds open_succeeded/open_failed itself
  }

  void notify(LinkState s) {
    const LinkState previous = state.exchange(s);
    if (s == LinkState::no_data) AtomicCounters::bump(counters.no_data_events);
    if (s == LinkState::disconnected && previous != LinkState::disconnected && ever_connected) {
      AtomicCounters::bump(counters.disconnects);
    }
    if (cb.on_state) {
      cb.on_state({s, s == LinkState::disconnected ? last_error : std::error_code{}});
    }
  }

  void rearm() {
    if (stopped) return;
    const auto wake = machine.next_wake();
    if (!wake) {
      if (armed_for) {
        ++timer_generation;
        wake_timer.cancel();
        armed_for.reset();
      }
      return;
    }
    if (armed_for && *armed_for <= *wake) return;  // an earlier wake re-arms when it fires
    armed_for = *wake;
    const std::uint64_t g = ++timer_generation;
    wake_timer.expires_after(std::max(Clock::duration::zero(), *wake - clock()));
    wake_timer.async_wait([self = shared_from_this(), g](boost::system::error_code ec) {
      if (ec || g != self->timer_generation || self->stopped) return;
      self->armed_for.reset();
      self->feed(LinkEvent::timer);
    });
  }

  // ---- port ----------------------------------------------------------------------------------

  void open_port() {
    boost::system::error_code ec;
    port.open(config.device_path, ec);
    if (!ec) port.set_option(asio::serial_port::baud_rate(config.baud_rate), ec);
    if (!ec) port.set_option(asio::serial_port::character_size(8), ec);
    if (!ec) port.set_option(asio::serial_port::parity(asio::serial_port::parity::none), ec);
    if (!ec) port.set_option(asio::serial_port::stop_bits(asio::serial_port::stop_bits::one), ec);
    if (!ec) {
      port.set_option(asio::serial_port::flow_control(asio::serial_port::flow_control::none), ec);
    }
    if (ec) {
      boost::system::error_code ignored;
      port.close(ignored);
      last_error = to_std(ec);
      AtomicCounters::bump(counters.open_failures);
      feed(LinkEvent::open_failed);
      return;
    }
    if (config.flush_input_on_open) ::tcflush(port.native_handle(), TCIFLUSH);
    framer.reset();
    ++generation;
    last_error.clear();
    AtomicCounters::bump(counters.connects);
    if (ever_connected) AtomicCounters::bump(counters.reconnects);
    ever_connected = true;
    const std::uint64_t g = generation;
    feed(LinkEvent::open_succeeded);
    if (g == generation && !stopped) start_read();
  }

  void close_port() {
    ++generation;
    boost::system::error_code ignored;
    port.close(ignored);
    init_timer.cancel();
    framer.reset();
    // Every pending command fails now. The one in flight keeps its bytes (async_write still
    // reads them) until its handler, which finds its callback already used.
    const std::size_t keep = writing ? 1 : 0;
    if (writing) finish_write(writes.front(), false);
    while (writes.size() > keep) {
      PendingWrite w = std::move(writes.back());
      writes.pop_back();
      finish_write(w, false);
    }
  }

  void start_read() {
    port.async_read_some(asio::buffer(rx), [self = shared_from_this(), g = generation](
                                               boost::system::error_code ec, std::size_t n) {
      self->on_read(g, ec, n);
    });
  }

  void on_read(std::uint64_t g, boost::system::error_code ec, std::size_t n) {
    if (g != generation || stopped) return;
    if (ec) {
      last_error = to_std(ec);
      feed(LinkEvent::io_failed);
      return;
    }
    counters.bytes_received.fetch_add(n, std::memory_order_relaxed);
    // One clock read per read(): every line it delivered arrived then (issue 12: two reads per
    // line were half the gateway's syscalls where a clock read is one, e.g. under UML).
    const Clock::time_point now = clock();
    framer.feed(
        std::span<const char>(rx.data(), n),
        [this, g, now](std::string_view line) {
          if (g == generation && !stopped) handle_line(line, now);
        },
        [this, g] {
          if (g != generation || stopped) return;
          AtomicCounters::bump(counters.rejected[static_cast<std::size_t>(RejectReason::too_long)]);
          if (cb.on_rejected) cb.on_rejected(RejectReason::too_long, {});
        });
    if (g == generation && !stopped) start_read();
  }

  void handle_line(std::string_view line, Clock::time_point now) {
    ParseResult result = parse_line(config.parser, line, now);
    if (auto* s = std::get_if<CompassSample>(&result)) {
      const HeadingSourceLock::Verdict v = heading_lock.admit(*s);
      if (v.event && cb.on_heading_source && !stopped) cb.on_heading_source(*v.event);
      if (!v.use) {
        reject(RejectReason::other_heading_source, line);
        return;
      }
      AtomicCounters::bump(counters.lines_accepted);
      s->number = ++samples_delivered;
      if (has_measurement(*s)) feed(LinkEvent::valid_sample, now);
      if (cb.on_sample && !stopped) cb.on_sample(*s);  // on_state may have stopped us
    } else if (const auto* r = std::get_if<Rejection>(&result)) {
      reject(r->reason, line);
    } else if (const auto* m = std::get_if<DeviceMessage>(&result)) {
      AtomicCounters::bump(counters.device_messages);
      if (cb.on_device_message) cb.on_device_message(*m, line);
    }
  }

  void reject(RejectReason reason, std::string_view line) {
    AtomicCounters::bump(counters.rejected[static_cast<std::size_t>(reason)]);
    if (cb.on_rejected) cb.on_rejected(reason, line);
  }

  // ---- writes ----------------------------------------------------------------------------------

  void send_init(std::size_t index, std::uint64_t g) {
    if (g != generation || stopped || index >= config.init_sequence.size()) return;
    enqueue(config.init_sequence[index], [self = shared_from_this(), index, g](bool ok) {
      if (!ok || g != self->generation || index + 1 >= self->config.init_sequence.size()) return;
      self->init_timer.expires_after(self->config.init_command_gap);
      self->init_timer.async_wait([self, index, g](boost::system::error_code ec) {
        if (!ec) self->send_init(index + 1, g);
      });
    });
  }

  void enqueue(std::string line, std::function<void(bool)> done) {
    PendingWrite w{std::move(line), std::move(done)};
    if (stopped || !machine.port_open()) {
      finish_write(w, false);
      return;
    }
    w.bytes += "\r\n";
    writes.push_back(std::move(w));
    write_next();
  }

  void write_next() {
    if (writing || writes.empty() || !machine.port_open()) return;
    writing = true;
    asio::async_write(port, asio::buffer(writes.front().bytes),
                      [self = shared_from_this(), g = generation](
                          boost::system::error_code ec, std::size_t) { self->on_written(g, ec); });
  }

  void on_written(std::uint64_t g, boost::system::error_code ec) {
    writing = false;
    PendingWrite w = std::move(writes.front());
    writes.pop_front();
    const bool ok = !ec && g == generation;
    if (!w.finished) finish_write(w, ok);
    if (ec && g == generation && !stopped) {
      last_error = to_std(ec);
      feed(LinkEvent::io_failed);
      return;
    }
    if (!machine.port_open()) {
      while (!writes.empty()) {
        PendingWrite rest = std::move(writes.front());
        writes.pop_front();
        finish_write(rest, false);
      }
      return;
    }
    write_next();
  }

  void finish_write(PendingWrite& w, bool ok) {
    w.finished = true;
    AtomicCounters::bump(ok ? counters.commands_written : counters.commands_failed);
    if (w.done) std::exchange(w.done, nullptr)(ok);
  }

  // ---- life cycle -----------------------------------------------------------------------------

  void start() {
    if (started || stopped) return;
    started = true;
    if (config.watch_device_path) {
      watch = std::make_unique<DevicePathWatch>(io, config.device_path, [weak = weak_from_this()] {
        if (auto self = weak.lock(); self && !self->stopped) {
          self->feed(LinkEvent::device_appeared);
        }
      });
    }
    feed(LinkEvent::start);
  }

  void stop() {
    if (stopped) return;
    apply(machine.handle(LinkEvent::stop, clock()));
    stopped = true;
    ++timer_generation;
    wake_timer.cancel();
    init_timer.cancel();
    watch.reset();
    // The callbacks stay (stop() may run inside one of them); `stopped` silences them.
  }

  asio::io_context& io;
  ReaderConfig config;
  ReaderCallbacks cb;
  ClockFn clock;
  asio::serial_port port;
  asio::steady_timer wake_timer;
  asio::steady_timer init_timer;
  LinkMachine machine;
  LineFramer framer;
  // Kept across reconnects: the instruments on a multiplexed line stay the same.
  HeadingSourceLock heading_lock;
  std::uint64_t samples_delivered = 0;  // CompassSample::number of the last one
  std::unique_ptr<DevicePathWatch> watch;
  // Sized for bursts: a flooded line or a driver's buffered backlog is taken in few reads.
  std::array<char, 4096> rx{};
  std::deque<PendingWrite> writes;
  bool writing = false;
  std::uint64_t generation = 0;  // bumped at every open and close: stale completions ignore
  std::uint64_t timer_generation = 0;
  std::optional<Clock::time_point> armed_for;
  std::error_code last_error;
  bool ever_connected = false;
  bool started = false;
  bool stopped = false;
  AtomicCounters counters;
  std::atomic<LinkState> state{LinkState::disconnected};
};

SerialReader::SerialReader(asio::io_context& io, ReaderConfig config, ReaderCallbacks callbacks,
                           ClockFn clock) {
  validate(config);
  impl_ = std::make_shared<Impl>(io, std::move(config), std::move(callbacks), std::move(clock));
}

SerialReader::~SerialReader() {
  impl_->stop();
}

void SerialReader::start() {
  asio::dispatch(impl_->io, [self = impl_] { self->start(); });
}

void SerialReader::stop() {
  asio::dispatch(impl_->io, [self = impl_] { self->stop(); });
}

void SerialReader::send_command(std::string line, std::function<void(bool)> done) {
  asio::dispatch(impl_->io,
                 [self = impl_, line = std::move(line), done = std::move(done)]() mutable {
                   self->enqueue(std::move(line), std::move(done));
                 });
}

ReaderCounters SerialReader::counters() const noexcept {
  return impl_->counters.snapshot();
}

LinkState SerialReader::state() const noexcept {
  return impl_->state.load();
}

}  // namespace cgw::serial
