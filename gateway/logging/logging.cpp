#include "gateway/logging/logging.hpp"

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <sys/stat.h>

namespace cgw::gateway {
namespace {

constexpr char kPriorityFlag = '*';

// Formats the "<N>" prefix of the journal format.
class SyslogPriorityFlag final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    const char text[] = {'<', static_cast<char>('0' + syslog_priority(msg.level)), '>'};
    dest.append(text, text + sizeof text);
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<SyslogPriorityFlag>();
  }
};

template <class T>
bool parse_unsigned(const char* begin, const char* end, T& out) noexcept {
  const auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc{} && ptr == end && begin != end;
}

}  // namespace

bool journal_stream_matches(const char* journal_stream, dev_t dev, ino_t ino) noexcept {
  if (journal_stream == nullptr) return false;
  const char* end = journal_stream + std::strlen(journal_stream);
  const char* colon = std::strchr(journal_stream, ':');
  if (colon == nullptr) return false;
  unsigned long long d = 0;
  unsigned long long i = 0;
  if (!parse_unsigned(journal_stream, colon, d) || !parse_unsigned(colon + 1, end, i)) {
    return false;
  }
  return d == static_cast<unsigned long long>(dev) && i == static_cast<unsigned long long>(ino);
}

LogFormat detect_log_format() noexcept {
  struct stat st {};
  if (::fstat(STDERR_FILENO, &st) != 0) return LogFormat::plain;
  return journal_stream_matches(std::getenv("JOURNAL_STREAM"), st.st_dev, st.st_ino)
             ? LogFormat::journal
             : LogFormat::plain;
}

int syslog_priority(spdlog::level::level_enum level) noexcept {
  switch (level) {
    case spdlog::level::trace:
    case spdlog::level::debug:
      return 7;  // LOG_DEBUG
    case spdlog::level::info:
      return 6;  // LOG_INFO
    case spdlog::level::warn:
      return 4;  // LOG_WARNING
    case spdlog::level::err:
      return 3;  // LOG_ERR
    case spdlog::level::critical:
      return 2;  // LOG_CRIT
    case spdlog::level::off:
    case spdlog::level::n_levels:
      break;
  }
  return 6;
}

spdlog::level::level_enum to_spdlog_level(LogLevel level) noexcept {
  switch (level) {
    case LogLevel::trace:
      return spdlog::level::trace;
    case LogLevel::debug:
      return spdlog::level::debug;
    case LogLevel::info:
      return spdlog::level::info;
    case LogLevel::warn:
      return spdlog::level::warn;
    case LogLevel::error:
      return spdlog::level::err;
    case LogLevel::critical:
      return spdlog::level::critical;
    case LogLevel::off:
      return spdlog::level::off;
  }
  return spdlog::level::info;
}

std::shared_ptr<spdlog::logger> make_logger(LogLevel level, LogFormat format,
                                            spdlog::sink_ptr sink) {
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  if (format == LogFormat::journal) {
    formatter->add_flag<SyslogPriorityFlag>(kPriorityFlag).set_pattern("%*%v");
  } else {
    formatter->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$: %v");
  }
  sink->set_formatter(std::move(formatter));
  auto logger = std::make_shared<spdlog::logger>("compass-gateway", std::move(sink));
  logger->set_level(to_spdlog_level(level));
  // stderr is unbuffered for us: a line must reach the journal even if we crash right after.
  logger->flush_on(spdlog::level::trace);
  return logger;
}

std::shared_ptr<spdlog::logger> setup_logging(LogLevel level) {
  const LogFormat format = detect_log_format();
  spdlog::sink_ptr sink;
  if (format == LogFormat::journal) {
    sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  } else {
    sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  }
  auto logger = make_logger(level, format, std::move(sink));
  spdlog::set_default_logger(logger);
  return logger;
}

}  // namespace cgw::gateway
