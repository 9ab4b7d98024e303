// Fuzzes the calibration file reader (gateway/persistence/calibration_file_format.hpp
// decode_calibration, and its UTC time parser) with arbitrary bytes, and with the bytes'
// checksum recomputed so that mutated payloads get past the CRC to the field checks.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "gateway/persistence/calibration_file_format.hpp"
#include "gateway/persistence/utc_time_text.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace cgw::gateway;
using nlohmann::json;

// The compass of the golden files in tests/data/gateway (and of the seed written below).
const SensorIdentity kGoldenIdentity{
    "hmr3300", "/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A10K1234-if00-port0"};

void check(const LoadResult& r, const SensorIdentity& expected) {
  // Every outcome is a value: loaded exactly when there is no problem, a detail otherwise; the
  // file-level outcomes (missing, unreadable) are the store's, never the format's.
  CGW_FUZZ_CHECK(r.record.has_value() == (r.problem == LoadProblem::none));
  CGW_FUZZ_CHECK(r.record.has_value() == r.detail.empty());
  CGW_FUZZ_CHECK(r.problem != LoadProblem::missing && r.problem != LoadProblem::unreadable);
  if (!r.record) return;
  const CalibrationRecord& c = *r.record;
  constexpr double kQuarterTurn = std::numbers::pi / 2 + 1e-12;  // 90 deg, the file's limit
  CGW_FUZZ_CHECK(c.identity == expected);
  CGW_FUZZ_CHECK(std::isfinite(c.misalignment.alpha_rad) &&
                 std::abs(c.misalignment.alpha_rad) <= kQuarterTurn);
  CGW_FUZZ_CHECK(std::isfinite(c.misalignment.beta_rad) &&
                 std::abs(c.misalignment.beta_rad) <= kQuarterTurn);
  CGW_FUZZ_CHECK(c.sigma_alpha_rad >= 0.0 && c.sigma_alpha_rad <= kQuarterTurn);
  CGW_FUZZ_CHECK(c.sigma_beta_rad >= 0.0 && c.sigma_beta_rad <= kQuarterTurn);
  CGW_FUZZ_CHECK(c.coverage_deg >= 0.0 && c.coverage_deg <= 360.0);
  CGW_FUZZ_CHECK(c.quality != cgw::calib::Quality::rejected);
  if (c.in_plane_iron) {
    CGW_FUZZ_CHECK(c.in_plane_iron->hard_iron_body_xy.allFinite());
    CGW_FUZZ_CHECK(c.in_plane_iron->soft_iron_correction.allFinite());
  }
  // A loaded record can be written again (no UB, no exception on its values).
  (void)encode_calibration(c);
}

// The document with "checksum" set to what its "payload" gives, and the identity it names.
struct Repaired {
  std::string bytes;
  SensorIdentity identity;
};
std::optional<Repaired> repaired(std::string_view bytes) {
  json doc = json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return std::nullopt;
  const auto payload = doc.find("payload");
  if (payload == doc.end() || !payload->is_object()) return std::nullopt;
  char checksum[16];
  std::snprintf(checksum, sizeof checksum, "crc32:%08x",
                crc32_ieee(payload->dump(-1, ' ', true, json::error_handler_t::replace)));
  Repaired out;
  for (const auto& [key, slot] :
       {std::pair{"protocol", &out.identity.protocol}, std::pair{"sensor", &out.identity.sensor}}) {
    const auto v = payload->find(key);
    if (v != payload->end() && v->is_string()) *slot = v->get<std::string>();
  }
  doc["checksum"] = checksum;
  out.bytes = doc.dump(-1, ' ', false, json::error_handler_t::replace);
  return out;
}

// The corpus script (tests/fuzz/make_corpus.py) asks for a seed written by the code itself:
// CGW_FUZZ_WRITE_SEED=FILE makes the target write encode_calibration() of a typical record.
void write_seed_if_asked() {
  const char* path = std::getenv("CGW_FUZZ_WRITE_SEED");
  if (path == nullptr) return;
  CalibrationRecord r;
  r.identity = kGoldenIdentity;
  r.committed_at = parse_utc("2025-03-01T12:00:00Z");
  r.misalignment.alpha_rad = 0.0218;
  r.misalignment.beta_rad = -0.0436;
  r.sigma_alpha_rad = 0.0002;
  r.sigma_beta_rad = 0.0003;
  r.quality = cgw::calib::Quality::poor;
  r.reasons = {cgw::calib::Reason::insufficient_coverage};
  r.samples = 288;
  r.coverage_deg = 290.5;
  r.in_plane_iron = cgw::calib::InPlaneIron{};
  std::ofstream(path, std::ios::binary) << encode_calibration(r);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  write_seed_if_asked();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = cgw::fuzz::as_text(data, size);
  check(decode_calibration(bytes, kGoldenIdentity), kGoldenIdentity);
  if (const auto r = repaired(bytes)) {
    check(decode_calibration(r->bytes, kGoldenIdentity), kGoldenIdentity);
    check(decode_calibration(r->bytes, r->identity), r->identity);
  }
  // The committed_at parser: what it accepts, it writes back identically.
  if (const auto t = parse_utc(bytes)) CGW_FUZZ_CHECK(format_utc(*t) == bytes);
  return 0;
}
