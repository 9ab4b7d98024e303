// Fuzzes the TOML configuration loader (gateway/config/config_loader.hpp) with arbitrary bytes
// as the text of the --config file (it reads a path only, so the bytes go to a temporary file),
// and the strict command-line value parsers (strict_parse.hpp) with the same text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unistd.h>
#include <variant>

#include "gateway/config/config_loader.hpp"
#include "gateway/config/gateway_config.hpp"
#include "gateway/config/strict_parse.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace cgw::gateway;

// One file per fuzzer process (libFuzzer's -jobs/-workers run several), removed at exit.
std::string g_config_path;

void remove_config_file() {
  std::error_code ignored;
  std::filesystem::remove(g_config_path, ignored);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("TMPDIR");
  g_config_path = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/cgw-fuzz-config-" +
                  std::to_string(::getpid()) + ".toml";
  std::atexit(remove_config_file);  // registered after g_config_path exists: runs before its end
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = cgw::fuzz::as_text(data, size);
  {
    std::ofstream out(g_config_path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    CGW_FUZZ_CHECK(static_cast<bool>(out.flush()));
  }
  const char* argv[] = {"compass-gateway", "--config", g_config_path.c_str(), nullptr};
  // Problems are values, never exceptions (an escaping one aborts, which libFuzzer reports).
  const ConfigOutcome outcome = load_config(3, argv);
  CGW_FUZZ_CHECK(!std::holds_alternative<InformationRequested>(outcome));
  if (const auto* e = std::get_if<ConfigError>(&outcome)) CGW_FUZZ_CHECK(!e->message.empty());
  if (const auto* cfg = std::get_if<GatewayConfig>(&outcome)) {
    // A loaded configuration passed the checks that combine keys.
    CGW_FUZZ_CHECK(!cgw::can::validate(id_scheme(cfg->can)).has_value());
  }

  if (const auto v = parse_finite_number(text)) CGW_FUZZ_CHECK(std::isfinite(*v));
  (void)parse_integer(text);
  (void)parse_boolean(text);
  return 0;
}
