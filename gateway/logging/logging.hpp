// Logging set-up for the daemon: spdlog to stderr with levels. Under systemd (stderr connected to
// the journal, detected through $JOURNAL_STREAM as sd-daemon(3) documents) every line starts
// with a "<N>" syslog priority prefix, which journald turns into the entry's PRIORITY, and
// carries no timestamp (the journal adds its own); elsewhere lines are plain, with a timestamp
// and the level name, coloured on a terminal.
#pragma once

#include <memory>
#include <string_view>

#include <spdlog/common.h>
#include <spdlog/logger.h>

#include <sys/types.h>

#include "gateway/config/gateway_config.hpp"

namespace cgw::gateway {

enum class LogFormat { plain, journal };

// True when `journal_stream` ("<device>:<inode>", both decimal, as systemd sets JOURNAL_STREAM)
// names the file whose fstat() gave `dev` and `ino`. Null or garbage: false.
bool journal_stream_matches(const char* journal_stream, dev_t dev, ino_t ino) noexcept;

// journal when $JOURNAL_STREAM names our stderr, else plain.
LogFormat detect_log_format() noexcept;

// sd-daemon(3) priority of a level: trace/debug 7, info 6, warn 4, error 3, critical 2.
int syslog_priority(spdlog::level::level_enum level) noexcept;

spdlog::level::level_enum to_spdlog_level(LogLevel level) noexcept;

// A logger named "compass-gateway" writing to `sink` in `format`, at `level`.
std::shared_ptr<spdlog::logger> make_logger(LogLevel level, LogFormat format,
                                            spdlog::sink_ptr sink);

// Makes a stderr logger (format detected) the spdlog default logger and returns it. Call once,
// first thing in main(), then again with the configured level once the configuration is read.
std::shared_ptr<spdlog::logger> setup_logging(LogLevel level);

}  // namespace cgw::gateway
