// 126996 Product Information: what the device is, sent as a 134-byte fast packet (priority 6) in
// answer to an ISO Request for it. Layout (canboat): NMEA 2000 version uint16 (0.001 steps),
// product code uint16, then four 32-byte texts -- model id, software version, model version,
// model serial code -- padded with 0xFF (as canboatjs writes them; a reader strips trailing 0xFF,
// NUL, space and '@'), certification level uint8, load equivalency uint8 (units of 50 mA).
// Pure and noexcept.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "can/nmea2000/fast_packet.hpp"
#include "can/nmea2000/fast_packet_assembler.hpp"
#include "can/nmea2000/fixed_string.hpp"
#include "can/nmea2000/n2k_codec.hpp"
#include "can/nmea2000/n2k_payload.hpp"

namespace cgw::can::n2k {

inline constexpr std::size_t kProductTextLength = 32;
using ProductText = FixedString<kProductTextLength>;

struct ProductInformation {
  static constexpr std::uint32_t kPgn = kPgnProductInformation;
  static constexpr std::size_t kPayloadSize = 134;
  static constexpr std::uint8_t kPriority = 6;

  std::uint16_t nmea2000_version = 2100;  // thousandths, as on the wire: 2100 = version 2.100
  std::uint16_t product_code = 0;         // 0..65532
  ProductText model_id{};
  ProductText software_version{};
  ProductText model_version{};
  ProductText model_serial_code{};
  std::uint8_t certification_level = 1;  // CERTIFICATION_LEVEL: 0 Level A, 1 Level B
  std::uint8_t load_equivalency = 1;     // LEN: bus current in units of 50 mA

  friend bool operator==(const ProductInformation&, const ProductInformation&) = default;
};

N2kPayload to_payload(const ProductInformation& m) noexcept;
// nullopt for a payload shorter than 134 bytes (longer ones: the extra bytes are ignored).
std::optional<ProductInformation> decode_product_information(
    std::span<const std::uint8_t> payload) noexcept;

// The frames of the next packet (the encoder keeps the PGN's sequence counter).
FastPacketFrames encode(const ProductInformation& m, const N2kRoute& r,
                        FastPacketEncoder& encoder) noexcept;
std::optional<Received<ProductInformation>> decode_product_information(
    const FastPacketMessage& packet) noexcept;

}  // namespace cgw::can::n2k
