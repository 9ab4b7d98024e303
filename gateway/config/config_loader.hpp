// Builds the gateway's settings (gateway/config/gateway_config.hpp) from the built-in defaults,
// then an optional TOML file (--config FILE), then the command line: a later source wins, key by
// key. Every key of the file has a command-line flag; --help lists them all with their defaults.
//
// Problems are values, never exceptions: a bad value, an unknown key, a TOML syntax error or an
// unknown flag yields a ConfigError whose message names the key (and the file position or the
// flag). The daemon prints it and exits with status 2 (kConfigErrorExitStatus).
#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>

#include "gateway/config/gateway_config.hpp"

namespace cgw::gateway {

inline constexpr int kConfigErrorExitStatus = 2;

// Every problem found, one per line, each naming its key, e.g.
// "serial.baud = 12345 (in /etc/x.toml): not a supported baud rate (2400|4800|...)".
struct ConfigError {
  std::string message;
};

// --help or --version was given: print `text` to stdout and exit with status 0.
struct InformationRequested {
  std::string text;
};

using ConfigOutcome = std::variant<GatewayConfig, InformationRequested, ConfigError>;

// argv[0] is the program name. The TOML file is read only when --config is given.
ConfigOutcome load_config(int argc, const char* const* argv);

// The same, on an App the caller prepared (e.g. with extra flags of its own, which it reads
// after a successful return). The configuration's options (and --config, --version) are added
// to `app`: call it once per App, and do not add options of the same names (CLI11 throws
// CLI::OptionAlreadyAdded, a programming error, not a configuration error).
ConfigOutcome load_config(CLI::App& app, int argc, const char* const* argv);

// Description of one configuration key, for documentation checks and tooling.
struct ConfigKeyInfo {
  std::string key;           // TOML "section.name", e.g. "serial.baud"
  std::string flag;          // command-line flag, e.g. "--baud"
  std::string type;          // INT, NUMBER, BOOL, TEXT or the choices "a|b|c"
  std::string default_text;  // the default as the file would spell it; "" when unset by default
  std::string description;
};

std::vector<ConfigKeyInfo> config_keys();

}  // namespace cgw::gateway
