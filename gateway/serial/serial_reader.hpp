// The compass's serial input on Boost.Asio: opens the device (2400..115200 baud, 8N1, raw),
// frames lines (gateway/serial/line_framer.hpp), parses them with the configured protocol
// (gateway/serial/protocol.hpp) and delivers CompassSamples (sensor frame; degrees, microtesla,
// g) with arrival times from an injected clock; on a line with several heading sources it uses
// one (gateway/serial/heading_source.hpp). The link's life cycle (connected / no_data /
// disconnected, reopen with backoff, the init sequence after every (re)connect) is decided by
// the pure LinkMachine (gateway/serial/link_machine.hpp); this class only performs its actions.
//
// Threading: everything runs on the given io_context. start(), stop(), send_command(),
// counters() and state() may be called from any thread; callbacks run on the io_context's
// thread. Destroy the reader on that thread or after the io_context has stopped running.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <boost/asio/io_context.hpp>

#include "gateway/serial/compass_sample.hpp"
#include "gateway/serial/heading_source.hpp"
#include "gateway/serial/line_framer.hpp"
#include "gateway/serial/link_machine.hpp"
#include "gateway/serial/parse_result.hpp"
#include "gateway/serial/protocol.hpp"
#include "gateway/serial/reader_counters.hpp"

namespace cgw::serial {

struct ReaderConfig {
  std::string device_path;  // e.g. /dev/ttyUSB0, a /dev/serial/by-id link, a pty or its link
  unsigned baud_rate = 19200;
  ParserConfig parser;
  std::size_t max_line_length = kDefaultMaxLineLength;
  // Sent after each (re)connect, one line each with CR LF appended, init_command_gap apart.
  // Beware: HMR3300 *H/*M are stored in NVM (see docs/serial-input.md), and *S toggles.
  std::vector<std::string> init_sequence;
  std::chrono::milliseconds init_command_gap{100};
  LinkTiming timing;
  // Which heading sentences are used when the line carries several (heading_source.hpp); the
  // others are rejected as other_heading_source.
  HeadingSourceSetting heading_source;
  bool watch_device_path = true;    // inotify hint for a fast reconnect
  bool flush_input_on_open = true;  // drop bytes the driver buffered before we opened
};

bool is_supported_baud_rate(unsigned baud) noexcept;
// Throws std::invalid_argument naming the bad setting.
void validate(const ReaderConfig& config);

struct LinkStateChange {
  LinkState state = LinkState::disconnected;
  std::error_code cause;  // for disconnected: the open/read/write error, if any
};

struct ReaderCallbacks {
  std::function<void(const CompassSample&)> on_sample;
  std::function<void(const LinkStateChange&)> on_state;
  // Optional: expected device traffic and rejected lines, with the line (valid during the call).
  std::function<void(const DeviceMessage&, std::string_view line)> on_device_message;
  std::function<void(RejectReason, std::string_view line)> on_rejected;
  // Optional: the heading source locked, replaced, or another one ignored (once each, not per
  // line): worth a log line at info level.
  std::function<void(const HeadingSourceEvent&)> on_heading_source;
};

class SerialReader {
 public:
  using ClockFn = std::function<Clock::time_point()>;

  // Throws std::invalid_argument for a bad configuration. `clock` defaults to Clock::now; it
  // must advance in real time (it also times the backoff and no_data).
  SerialReader(boost::asio::io_context& io, ReaderConfig config, ReaderCallbacks callbacks,
               ClockFn clock = {});
  ~SerialReader();
  SerialReader(const SerialReader&) = delete;
  SerialReader& operator=(const SerialReader&) = delete;

  void start();
  // Closes the port; the last callback is on_state(disconnected). No callbacks afterwards.
  void stop();

  // Queues one command line for the device (CR LF appended), e.g. "*S" or, for an HMR3000,
  // nmea_frame('#', "FA0.3=0"). done(true) once written; done(false) when not connected or the
  // write failed. Commands are written in order.
  void send_command(std::string line, std::function<void(bool written)> done = {});

  ReaderCounters counters() const noexcept;
  LinkState state() const noexcept;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace cgw::serial
