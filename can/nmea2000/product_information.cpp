#include "can/nmea2000/product_information.hpp"

namespace cgw::can::n2k {
namespace {

void put_u16(N2kPayload& p, std::uint16_t v) noexcept {
  p.push_back(static_cast<std::uint8_t>(v & 0xFFu));
  p.push_back(static_cast<std::uint8_t>(v >> 8));
}

void put_text(N2kPayload& p, const ProductText& t) noexcept {
  const std::string_view s = t.view();
  for (std::size_t i = 0; i < kProductTextLength; ++i)
    p.push_back(i < s.size() ? static_cast<std::uint8_t>(s[i]) : std::uint8_t{0xFF});
}

std::uint16_t get_u16(std::span<const std::uint8_t> p, std::size_t at) noexcept {
  return static_cast<std::uint16_t>(p[at] | p[at + 1] << 8);
}

// As canboat reads STRING_FIX: trailing 0xFF, NUL, space and '@' are padding; text ends at NUL.
ProductText get_text(std::span<const std::uint8_t> p, std::size_t at) noexcept {
  std::size_t len = kProductTextLength;
  while (len > 0) {
    const std::uint8_t c = p[at + len - 1];
    if (c != 0xFF && c != 0x00 && c != ' ' && c != '@') break;
    --len;
  }
  for (std::size_t i = 0; i < len; ++i) {
    if (p[at + i] == 0) {
      len = i;
      break;
    }
  }
  char buf[kProductTextLength];
  for (std::size_t i = 0; i < len; ++i)
    buf[i] = static_cast<char>(p[at + i]);
  return ProductText(std::string_view(buf, len));
}

}  // namespace

N2kPayload to_payload(const ProductInformation& m) noexcept {
  N2kPayload p;
  put_u16(p, m.nmea2000_version);
  put_u16(p, m.product_code);
  put_text(p, m.model_id);
  put_text(p, m.software_version);
  put_text(p, m.model_version);
  put_text(p, m.model_serial_code);
  p.push_back(m.certification_level);
  p.push_back(m.load_equivalency);
  return p;
}

std::optional<ProductInformation> decode_product_information(
    std::span<const std::uint8_t> p) noexcept {
  if (p.size() < ProductInformation::kPayloadSize) return std::nullopt;
  ProductInformation m;
  m.nmea2000_version = get_u16(p, 0);
  m.product_code = get_u16(p, 2);
  m.model_id = get_text(p, 4);
  m.software_version = get_text(p, 4 + kProductTextLength);
  m.model_version = get_text(p, 4 + 2 * kProductTextLength);
  m.model_serial_code = get_text(p, 4 + 3 * kProductTextLength);
  m.certification_level = p[4 + 4 * kProductTextLength];
  m.load_equivalency = p[5 + 4 * kProductTextLength];
  return m;
}

FastPacketFrames encode(const ProductInformation& m, const N2kRoute& r,
                        FastPacketEncoder& encoder) noexcept {
  const N2kPayload p = to_payload(m);
  return encoder.encode(id_for(ProductInformation::kPgn, ProductInformation::kPriority, r),
                        p.view());
}

std::optional<Received<ProductInformation>> decode_product_information(
    const FastPacketMessage& packet) noexcept {
  if (packet.id.pgn != ProductInformation::kPgn) return std::nullopt;
  const auto m = decode_product_information(packet.payload.view());
  if (!m) return std::nullopt;
  return Received<ProductInformation>{packet.id, *m};
}

}  // namespace cgw::can::n2k
