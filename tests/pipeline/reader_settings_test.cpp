// The [serial] settings reach the serial reader: reader_config() is what GatewayApp gives
// SerialReader, and on a real pty the configured init commands go out after the connect.
#include "gateway/pipeline/reader_settings.hpp"

#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/serial/reader_harness.hpp"
#include "tests/serial/test_pty.hpp"

namespace cgw::gateway {
// A namespace of its own: this file is compiled in a unity build with its siblings
// (cmake/CgwTesting.cmake), whose helpers may share its names.
namespace reader_settings_test {
namespace {

using namespace std::chrono_literals;

TEST(ReaderSettings, ConfiguredInitCommandsAreWrittenToTheDeviceAfterConnecting) {
  serial::test::TempDir dir;
  const std::string link = dir.path() + "/compass";
  serial::test::TestPty pty(link);
  GatewayConfig c;
  c.serial.device = link;
  c.serial.init_commands = {"*S", "#BA=19200", "*S"};
  serial::ReaderConfig rc = reader_config(c);
  EXPECT_EQ(rc.device_path, link);
  EXPECT_EQ(rc.init_sequence, c.serial.init_commands);
  rc.init_command_gap = 10ms;  // the 100 ms default only slows the test down
  serial::test::ReaderHarness h(rc);
  ASSERT_TRUE(h.wait_state(serial::LinkState::connected));
  EXPECT_EQ(pty.read_for(500ms), "*S\r\n#BA=19200\r\n*S\r\n");
}

TEST(ReaderSettings, NoInitCommandsByDefault) {
  EXPECT_TRUE(reader_config(GatewayConfig{}).init_sequence.empty());
}

TEST(ReaderSettings, TheLongestAcceptedInitSequenceIsAValidReaderConfig) {
  GatewayConfig c;
  c.serial.init_commands.assign(kMaxInitCommands, std::string(kMaxInitCommandBytes, '*'));
  EXPECT_NO_THROW(serial::validate(reader_config(c)));
}

}  // namespace
}  // namespace reader_settings_test

}  // namespace cgw::gateway
