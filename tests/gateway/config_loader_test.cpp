// Configuration: defaults (= the shipped DBC's IDs), the example file, precedence file <
// command line, and that every bad value is an error naming its key.
#include "gateway/config/config_loader.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "can/id_scheme.hpp"
#include "can/message_catalog.hpp"
#include "gateway/config/config_names.hpp"
#include "gateway/serial/protocol.hpp"
#include "tests/support/test_paths.hpp"

namespace cgw::gateway {
namespace {

using ::testing::HasSubstr;

const std::string kSource = cgw::test::source_dir();
const std::string kExample = kSource + "/gateway/compass-gateway.example.toml";

ConfigOutcome run(std::vector<std::string> args) {
  args.insert(args.begin(), "compass-gateway");
  std::vector<const char*> argv;
  for (const auto& a : args)
    argv.push_back(a.c_str());
  return load_config(static_cast<int>(argv.size()), argv.data());
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A TOML file in the test's temp directory.
class TomlFile {
 public:
  explicit TomlFile(const std::string& text) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("cfg_") + info->test_suite_name() + "_" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    path_ = ::testing::TempDir() + name + ".toml";
    std::ofstream(path_) << text;
  }
  TomlFile(const TomlFile&) = delete;
  TomlFile& operator=(const TomlFile&) = delete;
  ~TomlFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

GatewayConfig expect_config(const ConfigOutcome& o) {
  if (const auto* e = std::get_if<ConfigError>(&o)) {
    ADD_FAILURE() << "unexpected error: " << e->message;
    return {};
  }
  if (std::holds_alternative<InformationRequested>(o)) {
    ADD_FAILURE() << "unexpected --help/--version outcome";
    return {};
  }
  return std::get<GatewayConfig>(o);
}

std::string expect_error(const ConfigOutcome& o) {
  if (const auto* e = std::get_if<ConfigError>(&o)) return e->message;
  ADD_FAILURE() << "expected a configuration error";
  return {};
}

std::string help_text() {
  const auto help = run({"--help"});
  if (!std::holds_alternative<InformationRequested>(help)) {
    ADD_FAILURE() << "--help is not information";
    return {};
  }
  return std::get<InformationRequested>(help).text;
}

TEST(ConfigLoader, NoArgumentsGivesTheDefaults) {
  EXPECT_EQ(expect_config(run({})), GatewayConfig{});
}

TEST(ConfigLoader, DefaultsUseTheIdsOfTheShippedDbc) {
  const GatewayConfig cfg = expect_config(run({}));
  // The shipped DBC is generated from default_scheme(false, 0) (can/id_scheme.hpp) ...
  EXPECT_EQ(id_scheme(cfg.can), can::default_scheme(false, 0));
  // ... and the committed file carries those IDs (decimal in BO_ lines).
  const std::string dbc = read_text(kSource + "/dbc/compass_gateway.dbc");
  ASSERT_FALSE(dbc.empty());
  for (auto kind : {can::MessageKind::compass_heading, can::MessageKind::gateway_command,
                    can::MessageKind::gateway_health}) {
    const auto id = can::can_id(kind, id_scheme(cfg.can));
    EXPECT_THAT(dbc, HasSubstr("BO_ " + std::to_string(id) + " " +
                               std::string(can::message_spec(kind).name) + ":"));
  }
}

TEST(ConfigLoader, DefaultRatesAreTheCatalogCycleTimes) {
  const RateSettings r = expect_config(run({})).rates;
  EXPECT_DOUBLE_EQ(r.compass_heading_hz, 10.0);
  EXPECT_DOUBLE_EQ(r.calibration_status_active_hz, 2.0);
  EXPECT_DOUBLE_EQ(r.calibration_status_idle_hz, 0.2);
  EXPECT_DOUBLE_EQ(r.gateway_health_hz, 1.0);
  EXPECT_DOUBLE_EQ(r.compass_field_hz,
                   1000.0 / can::message_spec(can::MessageKind::compass_field).cycle_time_ms);
}

TEST(ConfigLoader, ExtendedIdsDefaultToTheExtendedBase) {
  const GatewayConfig cfg = expect_config(run({"--extended-ids", "true", "--node-id", "200"}));
  EXPECT_EQ(id_scheme(cfg.can), can::default_scheme(true, 200));
}

TEST(ConfigLoader, ExampleFileParsesAndEqualsTheDefaults) {
  EXPECT_EQ(expect_config(run({"--config", kExample})), GatewayConfig{});
}

TEST(ConfigLoader, ExampleDocsAndHelpMentionEveryKey) {
  const std::string example = read_text(kExample);
  const std::string docs = read_text(kSource + "/docs/configuration.md");
  const std::string help = help_text();
  ASSERT_FALSE(example.empty());
  ASSERT_FALSE(docs.empty());
  for (const auto& k : config_keys()) {
    const std::string name = k.key.substr(k.key.find('.') + 1);
    const std::string section = "[" + k.key.substr(0, k.key.find('.')) + "]";
    // In the example either set (`name =`) or, for keys unset by default, commented out.
    // (A plain search: <regex> made this the slowest test file to compile.)
    const std::string lines = "\n" + example;
    EXPECT_TRUE(lines.find("\n" + name + " = ") != std::string::npos ||
                lines.find("\n# " + name + " = ") != std::string::npos)
        << k.key << " missing in the example file";
    EXPECT_THAT(example, HasSubstr("\n" + section + "\n"));
    EXPECT_THAT(example, HasSubstr("[" + k.flag + "]")) << k.flag << " not in the example";
    EXPECT_THAT(docs, HasSubstr("`" + k.key + "`")) << k.key << " not in docs/configuration.md";
    EXPECT_THAT(docs, HasSubstr("`" + k.flag)) << k.flag << " not in docs/configuration.md";
    EXPECT_THAT(help, HasSubstr(k.flag)) << k.flag << " not in --help";
    EXPECT_THAT(help, HasSubstr("[" + k.key + "]")) << k.key << " not in --help";
  }
  EXPECT_THAT(help, HasSubstr("--config"));
}

TEST(ConfigLoader, HelpShowsDefaults) {
  const std::string help = help_text();
  EXPECT_THAT(help, HasSubstr("19200"));
  EXPECT_THAT(help, HasSubstr("hmr3300|hmr3000|os5000|nmea"));
  EXPECT_THAT(help, HasSubstr("/var/lib/compass-gateway/calibration.json"));
}

TEST(ConfigLoader, VersionIsInformation) {
  const auto out = run({"--version"});
  ASSERT_TRUE(std::holds_alternative<InformationRequested>(out));
  EXPECT_THAT(std::get<InformationRequested>(out).text, HasSubstr("compass-gateway"));
}

TEST(ConfigLoader, FileOverridesDefaultsAndCommandLineOverridesFile) {
  TomlFile f(R"(
[serial]
device = "/dev/ttyS1"
baud = 9600
protocol = "nmea"
[can]
node_id = 3
[output]
declination_deg = -4.5
heading_reference = "true"
[calibration]
access_key = 4242
)");
  const GatewayConfig from_file = expect_config(run({"--config", f.path()}));
  EXPECT_EQ(from_file.serial.device, "/dev/ttyS1");
  EXPECT_EQ(from_file.serial.baud, 9600);
  EXPECT_EQ(from_file.serial.protocol, SerialProtocol::nmea);
  EXPECT_EQ(from_file.can.node_id, 3);
  EXPECT_EQ(from_file.output.declination_deg, -4.5);
  EXPECT_EQ(from_file.output.heading_reference, can::HeadingReference::true_north);
  EXPECT_EQ(from_file.calibration.access_key, 4242);
  EXPECT_EQ(from_file.can.interface, "can0");  // untouched keys keep their defaults

  // Where --config stands among the flags does not matter: the command line always wins.
  const GatewayConfig both = expect_config(
      run({"--baud", "38400", "--config", f.path(), "--node-id", "7", "--declination", "2"}));
  EXPECT_EQ(both.serial.baud, 38400);
  EXPECT_EQ(both.can.node_id, 7);
  EXPECT_EQ(both.output.declination_deg, 2.0);
  EXPECT_EQ(both.serial.device, "/dev/ttyS1");  // from the file
  EXPECT_EQ(both.serial.protocol, SerialProtocol::nmea);
  EXPECT_EQ(both.calibration.access_key, 4242);
}

TEST(ConfigLoader, EveryKeyIsSettableFromTheCommandLine) {
  const GatewayConfig c = expect_config(run({
      "--serial",
      "/dev/serial/by-id/usb-X",
      "--baud",
      "4800",
      "--protocol",
      "os5000",
      "--pitch-roll-order",
      "roll-pitch",
      "--magnetometer-scale",
      "0.25",
      "--no-data-timeout",
      "2.5",
      "--accept-missing-checksum",
      "yes",
      "--heading-source",
      "04HDM",
      "--sensor-id",
      "SN1234",
      "--init-command",
      "*S",
      "--init-command",
      "#FA0.3=1*26",
      "--can",
      "vcan1",
      "--node-id",
      "5",
      "--can-base-id",
      "0x600",
      "--extended-ids",
      "false",
      "--command-budget",
      "25",
      "--command-burst",
      "5",
      "--tx-mode",
      "schedule",
      "--heading-rate",
      "20",
      "--field-rate",
      "5",
      "--raw-field-rate",
      "1",
      "--status-rate-active",
      "4",
      "--status-rate-idle",
      "0.5",
      "--health-rate",
      "0.5",
      "--heading-reference",
      "true",
      "--declination",
      "-12.25",
      "--compensation",
      "small-angle",
      "--iron-correction",
      "on",
      "--raw-field",
      "off",
      "--calibration-file",
      "/tmp/cal.json",
      "--calibration-timeout",
      "120",
      "--target-coverage",
      "300",
      "--min-samples",
      "100",
      "--max-angle",
      "10",
      "--calibration-method",
      "paper",
      "--access-key",
      "-77",
      "--allow-mode-switch",
      "false",
      "--log-level",
      "debug",
      "--profile",
      "nmea2000",
      "--n2k-address",
      "77",
      "--n2k-unique-number",
      "123456",
      "--n2k-manufacturer-code",
      "999",
      "--n2k-device-instance",
      "9",
      "--n2k-system-instance",
      "3",
      "--n2k-device-function",
      "140",
      "--n2k-device-class",
      "60",
      "--n2k-heading-rate",
      "20",
      "--n2k-rate-of-turn-rate",
      "5",
      "--n2k-attitude-rate",
      "2",
      "--n2k-variation-rate",
      "0.5",
      "--n2k-field-rate",
      "4",
      "--n2k-heartbeat-rate",
      "0.1",
      "--n2k-disturbed-heading",
      "measured",
      "--j1939-address",
      "140",
      "--j1939-identity-number",
      "777",
      "--j1939-manufacturer-code",
      "100",
      "--j1939-industry-group",
      "1",
      "--j1939-vehicle-system",
      "12",
      "--j1939-vehicle-system-instance",
      "2",
      "--j1939-function",
      "131",
      "--j1939-function-instance",
      "4",
      "--j1939-ecu-instance",
      "5",
      "--j1939-arbitrary-address",
      "false",
      "--j1939-accept-commanded-address",
      "true",
      "--j1939-vds-rate",
      "5",
      "--j1939-ssi-rate",
      "20",
      "--j1939-calibration-stale-days",
      "30",
  }));
  GatewayConfig e;
  e.serial.device = "/dev/serial/by-id/usb-X";
  e.serial.baud = 4800;
  e.serial.protocol = SerialProtocol::os5000;
  e.serial.pitch_roll_order = PitchRollOrder::roll_pitch;
  e.serial.magnetometer_scale_uT = 0.25;
  e.serial.no_data_timeout = std::chrono::milliseconds(2500);
  e.serial.accept_missing_checksum = true;
  e.serial.heading_source = *serial::heading_source_from_name("04HDM");
  e.serial.sensor_id = "SN1234";
  e.serial.init_commands = {"*S", "#FA0.3=1*26"};
  e.can.interface = "vcan1";
  e.can.node_id = 5;
  e.can.base_id = 0x600;
  e.can.extended_ids = false;
  e.can.command_budget_per_s = 25.0;
  e.can.command_budget_burst = 5;
  e.rates = {20.0, 5.0, 1.0, 4.0, 0.5, 0.5, TxMode::schedule};
  e.output.heading_reference = can::HeadingReference::true_north;
  e.output.declination_deg = -12.25;
  e.output.compensation = CompensationMethod::small_angle;
  e.output.iron_correction = true;
  e.output.raw_field = false;
  e.calibration.file = "/tmp/cal.json";
  e.calibration.timeout = std::chrono::seconds(120);
  e.calibration.target_coverage_deg = 300.0;
  e.calibration.min_samples = 100;
  e.calibration.max_angle_deg = 10.0;
  e.calibration.method = calib::Method::paper;
  e.calibration.access_key = -77;
  e.calibration.allow_sensor_mode_switch = false;
  e.log.level = LogLevel::debug;
  e.can.profile = ProfileKind::nmea2000;
  e.nmea2000.preferred_address = 77;
  e.nmea2000.unique_number = 123456;
  e.nmea2000.manufacturer_code = 999;
  e.nmea2000.device_instance = 9;
  e.nmea2000.system_instance = 3;
  e.nmea2000.device_function = 140;
  e.nmea2000.device_class = 60;
  e.nmea2000.heading_hz = 20.0;
  e.nmea2000.rate_of_turn_hz = 5.0;
  e.nmea2000.attitude_hz = 2.0;
  e.nmea2000.variation_hz = 0.5;
  e.nmea2000.field_hz = 4.0;
  e.nmea2000.heartbeat_hz = 0.1;
  e.nmea2000.disturbed_heading = DisturbedHeading::measured;
  e.j1939.preferred_address = 140;
  e.j1939.identity_number = 777;
  e.j1939.manufacturer_code = 100;
  e.j1939.industry_group = 1;
  e.j1939.vehicle_system = 12;
  e.j1939.vehicle_system_instance = 2;
  e.j1939.function = 131;
  e.j1939.function_instance = 4;
  e.j1939.ecu_instance = 5;
  e.j1939.arbitrary_address_capable = false;
  e.j1939.accept_commanded_address = true;
  e.j1939.vds_hz = 5.0;
  e.j1939.ssi_hz = 20.0;
  e.j1939.calibration_stale_days = 30;
  EXPECT_EQ(c, e);
  // The list above has one flag per key of the table.
  EXPECT_EQ(config_keys().size(), 66u);
}

// Issue 12: send on sample is the default where latency matters; J1939 keeps its fixed rate.
TEST(ConfigLoader, TxModeDefaultsPerProfileAndCanBeSet) {
  GatewayConfig c;
  EXPECT_EQ(tx_mode_of(c), TxMode::on_sample);
  c.can.profile = ProfileKind::nmea2000;
  EXPECT_EQ(tx_mode_of(c), TxMode::on_sample);
  c.can.profile = ProfileKind::j1939;
  EXPECT_EQ(tx_mode_of(c), TxMode::schedule);
  c.rates.tx_mode = TxMode::on_sample;
  EXPECT_EQ(tx_mode_of(c), TxMode::on_sample);
  EXPECT_EQ(expect_config(run({"--tx-mode", "on-sample", "--profile", "j1939"})).rates.tx_mode,
            TxMode::on_sample);
}

struct BadValue {
  std::vector<std::string> args;
  std::string must_name;  // the key (or flag, or file) the message must name
};

class CommandLineBadValue : public ::testing::TestWithParam<BadValue> {};

TEST_P(CommandLineBadValue, IsAnErrorNamingTheKey) {
  const std::string msg = expect_error(run(GetParam().args));
  EXPECT_THAT(msg, HasSubstr(GetParam().must_name)) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Values, CommandLineBadValue,
    ::testing::Values(
        BadValue{{"--baud", "12345"}, "serial.baud"}, BadValue{{"--baud", "fast"}, "serial.baud"},
        BadValue{{"--baud", "19200x"}, "serial.baud"},
        BadValue{{"--protocol", "hmr9999"}, "serial.protocol"},
        BadValue{{"--serial", ""}, "serial.device"},
        BadValue{{"--pitch-roll-order", "yaw"}, "serial.pitch_roll_order"},
        BadValue{{"--magnetometer-scale", "0"}, "serial.magnetometer_scale_uT"},
        BadValue{{"--magnetometer-scale", "nan"}, "serial.magnetometer_scale_uT"},
        BadValue{{"--no-data-timeout", "0"}, "serial.no_data_timeout_s"},
        BadValue{{"--accept-missing-checksum", "maybe"}, "serial.accept_missing_checksum"},
        BadValue{{"--sensor-id", "a\tb"}, "serial.sensor_id"},
        BadValue{{"--can", "a-very-long-interface-name"}, "can.interface"},
        BadValue{{"--node-id", "-1"}, "can.node_id"},
        BadValue{{"--node-id", "16"}, "can.node_id"},  // 11-bit IDs: 0..15
        BadValue{{"--node-id", "254", "--extended-ids", "true"}, "can.node_id"},
        BadValue{{"--can-base-id", "0x501"}, "can.base_id"},  // not aligned
        BadValue{{"--can-base-id", "0x800"}, "can.base_id"},  // not 11-bit
        BadValue{{"--extended-ids", "2"}, "can.extended_ids"},
        BadValue{{"--heading-rate", "0"}, "rates.compass_heading_hz"},
        BadValue{{"--field-rate", "1000"}, "rates.compass_field_hz"},
        BadValue{{"--raw-field-rate", "-1"}, "rates.compass_field_raw_hz"},
        BadValue{{"--status-rate-active", "inf"}, "rates.calibration_status_active_hz"},
        BadValue{{"--status-rate-idle", "5"}, "rates.calibration_status_idle_hz"},  // > active
        BadValue{{"--health-rate", "x"}, "rates.gateway_health_hz"},
        BadValue{{"--heading-reference", "grid"}, "output.heading_reference"},
        BadValue{{"--declination", "180.5"}, "output.declination_deg"},
        BadValue{{"--compensation", "approximate"}, "output.compensation"},
        BadValue{{"--iron-correction", "2"}, "output.iron_correction"},
        BadValue{{"--raw-field", "enabled"}, "output.raw_field"},
        BadValue{{"--calibration-file", ""}, "calibration.file"},
        BadValue{{"--calibration-timeout", "0"}, "calibration.timeout_s"},
        BadValue{{"--calibration-timeout", "1.5"}, "calibration.timeout_s"},
        BadValue{{"--target-coverage", "45"}, "calibration.target_coverage_deg"},
        BadValue{{"--min-samples", "2"}, "calibration.min_samples"},
        BadValue{{"--max-angle", "0"}, "calibration.max_angle_deg"},
        BadValue{{"--calibration-method", "magic"}, "calibration.method"},
        BadValue{{"--access-key", "4294967296"}, "calibration.access_key"},
        BadValue{{"--allow-mode-switch", "sometimes"}, "calibration.allow_sensor_mode_switch"},
        BadValue{{"--log-level", "verbose"}, "log.level"},
        BadValue{{"--n2k-disturbed-heading", "frozen"}, "nmea2000.disturbed_heading"},
        BadValue{{"--no-such-flag", "1"}, "--no-such-flag"},
        BadValue{{"--config", "/nonexistent/compass.toml"}, "/nonexistent/compass.toml"},
        BadValue{{"--config", "/"}, "/"}));

struct BadFile {
  std::string toml;
  std::string must_name;
};

class FileBadValue : public ::testing::TestWithParam<BadFile> {};

TEST_P(FileBadValue, IsAnErrorNamingTheKeyAndTheFile) {
  TomlFile f(GetParam().toml);
  const std::string msg = expect_error(run({"--config", f.path()}));
  EXPECT_THAT(msg, HasSubstr(GetParam().must_name)) << msg;
  EXPECT_THAT(msg, HasSubstr(f.path())) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Values, FileBadValue,
    ::testing::Values(
        BadFile{"[serial]\nbaud = 12345\n", "serial.baud"},
        BadFile{"[serial]\nbaud = \"19200\"\n", "serial.baud"},  // wrong type
        BadFile{"[serial]\nbaud = 19200.0\n", "serial.baud"},    // float for an integer
        BadFile{"[serial]\nprotocol = 3\n", "serial.protocol"},
        BadFile{"[serial]\nbauds = 19200\n", "serial.bauds"},  // unknown key (typo)
        BadFile{"[sreial]\nbaud = 19200\n", "sreial.baud"},    // unknown section
        BadFile{"baud = 19200\n", "baud"},                     // key outside a section
        BadFile{"[can]\nnode_id = 99\n", "can.node_id"},
        BadFile{"[can]\nbase_id = 0x123\n", "can.base_id"},
        BadFile{"[rates]\ncompass_heading_hz = true\n", "rates.compass_heading_hz"},
        BadFile{"[output]\ndeclination_deg = -200\n", "output.declination_deg"},
        BadFile{"[output]\nraw_field = \"yes\"\n", "output.raw_field"},
        BadFile{"[calibration]\naccess_key = 99999999999\n", "calibration.access_key"},
        BadFile{"[calibration]\nmin_samples = [1, 2]\n", "calibration.min_samples"},
        BadFile{"[log]\nlevel = \"loud\"\n", "log.level"},
        BadFile{"[nmea2000]\ndisturbed_heading = \"not_available\"\n",
                "nmea2000.disturbed_heading"},
        BadFile{"[serial\nbaud = 1\n", ":1:"}));  // TOML syntax error: file:line:column

TEST(ConfigLoader, EveryProblemIsReportedOnItsOwnLine) {
  TomlFile f("[serial]\nbaud = 1\n[log]\nlevel = \"loud\"\n");
  const std::string msg = expect_error(run({"--config", f.path(), "--node-id", "99"}));
  EXPECT_THAT(msg, HasSubstr("serial.baud"));
  EXPECT_THAT(msg, HasSubstr("log.level"));
  EXPECT_THAT(msg, HasSubstr("can.node_id"));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 2) << msg;
}

TEST(ConfigLoader, HexAndDecimalBaseIdsAreTheSame) {
  EXPECT_EQ(expect_config(run({"--can-base-id", "0x700"})).can.base_id,
            expect_config(run({"--can-base-id", "1792"})).can.base_id);
  TomlFile f("[can]\nbase_id = 0x700\n");
  EXPECT_EQ(expect_config(run({"--config", f.path()})).can.base_id, 0x700u);
}

TEST(ConfigLoader, IntegerValuesAreAcceptedForNumberKeys) {
  TomlFile f("[output]\ndeclination_deg = 3\n[rates]\ncompass_heading_hz = 5\n");
  const GatewayConfig c = expect_config(run({"--config", f.path()}));
  EXPECT_EQ(c.output.declination_deg, 3.0);
  EXPECT_DOUBLE_EQ(c.rates.compass_heading_hz, 5.0);
}

TEST(ConfigLoader, AccessKeyIsNeverShownInHelp) {
  const auto help = run({"--access-key", "987654", "--help"});
  ASSERT_TRUE(std::holds_alternative<InformationRequested>(help));
  EXPECT_THAT(std::get<InformationRequested>(help).text, ::testing::Not(HasSubstr("987654")));
}

TEST(ConfigLoader, ExtraOptionsOfTheCallerCoexist) {
  CLI::App app{"test"};
  bool print_dbc = false;
  app.add_flag("--print-dbc", print_dbc, "Print the DBC");
  std::vector<const char*> argv{"compass-gateway", "--print-dbc", "--baud", "9600"};
  const auto out = load_config(app, static_cast<int>(argv.size()), argv.data());
  EXPECT_EQ(expect_config(out).serial.baud, 9600);
  EXPECT_TRUE(print_dbc);
}

TEST(ConfigNames, MethodNamesAreCalibs) {
  for (const auto& [method, name] : EnumNames<calib::Method>::names) {
    EXPECT_EQ(name, calib::to_string(method));
  }
}

TEST(ConfigNames, ProtocolNamesAreTheSerialInputs) {
  for (const auto& [protocol, name] : EnumNames<SerialProtocol>::names) {
    EXPECT_EQ(name, serial::protocol_name(protocol));
    EXPECT_EQ(serial::protocol_from_name(name), protocol);
  }
  EXPECT_EQ(name_choices<SerialProtocol>(), serial::protocol_names());
}

TEST(ConfigNames, RoundTrip) {
  for (const auto& [p, name] : EnumNames<SerialProtocol>::names) {
    EXPECT_EQ(enum_from_name<SerialProtocol>(name), p);
    EXPECT_EQ(name_of(p), name);
  }
  EXPECT_FALSE(enum_from_name<LogLevel>("INFO").has_value());  // names are exact
  EXPECT_EQ(name_choices<CompensationMethod>(), "exact|small-angle");
}

// Issue 15: what 127250 carries while the field is disturbed; not available by default.
TEST(ConfigLoader, DisturbedHeadingIsNotAvailableByDefaultAndCanBeMeasured) {
  EXPECT_EQ(GatewayConfig{}.nmea2000.disturbed_heading, DisturbedHeading::not_available);
  EXPECT_EQ(name_choices<DisturbedHeading>(), "not-available|measured");
  TomlFile f("[nmea2000]\ndisturbed_heading = \"measured\"\n");
  EXPECT_EQ(expect_config(run({"--config", f.path()})).nmea2000.disturbed_heading,
            DisturbedHeading::measured);
  EXPECT_EQ(expect_config(run({"--config", f.path(), "--n2k-disturbed-heading", "not-available"}))
                .nmea2000.disturbed_heading,
            DisturbedHeading::not_available);
}

TEST(ConfigLoader, InitCommandsAreAListInTheFileAndARepeatedFlag) {
  EXPECT_TRUE(GatewayConfig{}.serial.init_commands.empty()) << "nothing is sent by default";
  TomlFile f(R"(
[serial]
init_commands = ["*S", "#BA=19200", "*S"]
)");
  EXPECT_EQ(expect_config(run({"--config", f.path()})).serial.init_commands,
            (std::vector<std::string>{"*S", "#BA=19200", "*S"}));
  // The command line replaces the file's list as a whole, in the order of the flags ...
  EXPECT_EQ(expect_config(run({"--config", f.path(), "--init-command", "*Q", "--init-command",
                               "#FA0.3=1*26"}))
                .serial.init_commands,
            (std::vector<std::string>{"*Q", "#FA0.3=1*26"}));
  // ... and one empty value clears it.
  EXPECT_TRUE(expect_config(run({"--config", f.path(), "--init-command", ""}))
                  .serial.init_commands.empty());
  TomlFile empty("[serial]\ninit_commands = []\n");
  EXPECT_TRUE(expect_config(run({"--config", empty.path()})).serial.init_commands.empty());
}

TEST(ConfigLoader, InitCommandsMustBeShortPrintableAsciiLines) {
  struct Case {
    std::string toml_value;
    std::string reason;
  };
  const std::string too_long(kMaxInitCommandBytes + 1, 'A');
  std::string too_many = "[";
  for (std::size_t i = 0; i <= kMaxInitCommands; ++i)
    too_many += std::string(i ? ", " : "") + "\"*S\"";
  too_many += "]";
  const std::vector<Case> cases{
      {R"(["*S\r\n"])", "command 1 contains a byte that is not printable ASCII (0x0D)"},
      {R"(["*S", "*H\u00e9"])", "command 2 contains a byte that is not printable ASCII (0xC3)"},
      {R"(["*S", ""])", "command 2 is empty"},
      {"[\"" + too_long + "\"]", "command 1 is longer than 80 bytes"},
      {too_many, "more than 16 commands"},
      {R"("*S")", "expected an array of strings"},
      {R"(["*S", 5])", "expected an array of strings"},
  };
  for (const Case& c : cases) {
    TomlFile f("[serial]\ninit_commands = " + c.toml_value + "\n");
    const std::string msg = expect_error(run({"--config", f.path()}));
    EXPECT_THAT(msg, HasSubstr(f.path() + ":2:17: serial.init_commands = ")) << c.toml_value;
    EXPECT_THAT(msg, HasSubstr(c.reason)) << c.toml_value;
  }
  const std::string cli = expect_error(run({"--init-command", "*S", "--init-command", "\t*M"}));
  EXPECT_THAT(cli, HasSubstr("--init-command \"*S\" --init-command \"\\t*M\" "
                             "(serial.init_commands): command 2 contains a byte that is not "
                             "printable ASCII (0x09)"));
}

TEST(ConfigLoader, ExitStatusForErrorsIsTwo) {
  EXPECT_EQ(kConfigErrorExitStatus, 2);
}

}  // namespace
}  // namespace cgw::gateway
