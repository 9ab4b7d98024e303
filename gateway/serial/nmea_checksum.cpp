#include "gateway/serial/nmea_checksum.hpp"

namespace cgw::serial {
namespace {

std::optional<std::uint8_t> hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return static_cast<std::uint8_t>(c - '0');
  if (c >= 'A' && c <= 'F') return static_cast<std::uint8_t>(c - 'A' + 10);
  if (c >= 'a' && c <= 'f') return static_cast<std::uint8_t>(c - 'a' + 10);
  return std::nullopt;
}

}  // namespace

std::uint8_t nmea_checksum(std::string_view payload) noexcept {
  std::uint8_t x = 0;
  for (char c : payload)
    x = static_cast<std::uint8_t>(x ^ static_cast<unsigned char>(c));
  return x;
}

std::array<char, 2> checksum_hex(std::uint8_t checksum) noexcept {
  constexpr std::string_view digits = "0123456789ABCDEF";
  return {digits[checksum >> 4], digits[checksum & 0x0F]};
}

UnframedSentence unframe_sentence(std::string_view line) noexcept {
  while (!line.empty() && line.back() == ' ')
    line.remove_suffix(1);
  if (!line.empty()) line.remove_prefix(1);  // the lead character
  const std::size_t star = line.find('*');
  if (star == std::string_view::npos) return {line, ChecksumStatus::missing};
  const std::string_view payload = line.substr(0, star);
  const std::string_view hex = line.substr(star + 1);
  if (hex.size() != 2) return {payload, ChecksumStatus::malformed};
  const auto hi = hex_value(hex[0]);
  const auto lo = hex_value(hex[1]);
  if (!hi || !lo) return {payload, ChecksumStatus::malformed};
  const auto given = static_cast<std::uint8_t>((*hi << 4) | *lo);
  return {payload,
          given == nmea_checksum(payload) ? ChecksumStatus::valid : ChecksumStatus::mismatch};
}

std::optional<RejectReason> checksum_rejection(ChecksumStatus status,
                                               bool require_checksum) noexcept {
  if (status == ChecksumStatus::mismatch || status == ChecksumStatus::malformed) {
    return RejectReason::bad_checksum;
  }
  if (status == ChecksumStatus::missing && require_checksum) return RejectReason::missing_checksum;
  return std::nullopt;
}

std::string nmea_frame(char lead, std::string_view payload) {
  const auto hex = checksum_hex(nmea_checksum(payload));
  std::string out;
  out.reserve(payload.size() + 4);
  out.push_back(lead);
  out.append(payload);
  out.push_back('*');
  out.append(hex.data(), hex.size());
  return out;
}

}  // namespace cgw::serial
