// Logging: the journal format carries sd-daemon priority prefixes, the plain one a timestamp and
// the level; $JOURNAL_STREAM is matched against stderr's device and inode.
#include "gateway/logging/logging.hpp"

#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

namespace cgw::gateway {
namespace {

using ::testing::HasSubstr;

std::string log_lines(LogLevel level, LogFormat format) {
  std::ostringstream out;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(out);
  auto logger = make_logger(level, format, sink);
  logger->debug("debug {}", 1);
  logger->info("calibration loaded from {}", "/var/lib/x");
  logger->warn("sensor disconnected");
  logger->error("write failed: {}", "No space left on device");
  logger->critical("giving up");
  return out.str();
}

TEST(Logging, JournalFormatHasPriorityPrefixesAndNoTimestamp) {
  EXPECT_EQ(log_lines(LogLevel::debug, LogFormat::journal),
            "<7>debug 1\n"
            "<6>calibration loaded from /var/lib/x\n"
            "<4>sensor disconnected\n"
            "<3>write failed: No space left on device\n"
            "<2>giving up\n");
}

TEST(Logging, PlainFormatHasTimestampAndLevel) {
  const std::string text = log_lines(LogLevel::info, LogFormat::plain);
  // gtest's POSIX regex, not <regex> (which costs the most compile time of any header here).
  EXPECT_THAT(text, ::testing::ContainsRegex("[0-9]{4}-[0-9]{2}-[0-9]{2} [0-9]{2}:[0-9]{2}:[0-9]{2}"
                                             "\\.[0-9]{3} warning: sensor disconnected"));
  EXPECT_THAT(text, HasSubstr("info: calibration loaded"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("debug 1")));  // below the level
  EXPECT_THAT(text, ::testing::Not(HasSubstr("<6>")));
}

TEST(Logging, LevelOffSilencesEverything) {
  EXPECT_EQ(log_lines(LogLevel::off, LogFormat::journal), "");
}

TEST(Logging, JournalStreamMustNameOurStderr) {
  EXPECT_TRUE(journal_stream_matches("8:12345", 8, 12345));
  EXPECT_FALSE(journal_stream_matches("8:12345", 8, 12346));
  EXPECT_FALSE(journal_stream_matches("9:12345", 8, 12345));
  EXPECT_FALSE(journal_stream_matches(nullptr, 8, 12345));
  for (const char* bad : {"", ":", "8:", ":12345", "8-12345", "8:12345x", "x:1"}) {
    EXPECT_FALSE(journal_stream_matches(bad, 8, 12345)) << bad;
  }
}

TEST(Logging, PrioritiesFollowSdDaemon) {
  EXPECT_EQ(syslog_priority(spdlog::level::trace), 7);
  EXPECT_EQ(syslog_priority(spdlog::level::info), 6);
  EXPECT_EQ(syslog_priority(spdlog::level::warn), 4);
  EXPECT_EQ(syslog_priority(spdlog::level::err), 3);
  EXPECT_EQ(syslog_priority(spdlog::level::critical), 2);
}

TEST(Logging, SetupInstallsTheDefaultLogger) {
  auto logger = setup_logging(LogLevel::warn);
  EXPECT_EQ(spdlog::default_logger(), logger);
  EXPECT_EQ(logger->level(), spdlog::level::warn);
  EXPECT_EQ(to_spdlog_level(LogLevel::error), spdlog::level::err);
}

}  // namespace
}  // namespace cgw::gateway
