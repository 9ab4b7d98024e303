// Fuzzes the J1939 payload decoders (can/j1939/: 65256, 61459, DM1/DM2, native messages, commands,
// catalog codec) with parameter groups as the kernel's J1939 stack delivers them: input = PGN
// (3 bytes, little-endian), source, destination, then up to 1785 payload bytes.
#include <cstddef>
#include <cstdint>
#include <span>

#include "can/j1939/j1939_id.hpp"
#include "can/j1939/j1939_message.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/j1939_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace j = cgw::can::j1939;
  constexpr std::size_t kHeader = 5;
  if (size < kHeader) return 0;
  j::J1939Id id;
  id.pgn = (std::uint32_t{data[0]} | std::uint32_t{data[1]} << 8 | std::uint32_t{data[2]} << 16) &
           0x3FFFFu;
  id.source = data[3];
  id.destination = data[4];
  if (j::is_pdu1_pgn(id.pgn)) {
    id.pgn &= ~0xFFu;  // the stack delivers a PDU1 PGN with its low byte 0
  } else {
    id.destination = j::kGlobalAddress;
  }
  std::span<const std::uint8_t> payload(data + kHeader, size - kHeader);
  if (payload.size() > j::kMaxJ1939Data) payload = payload.first(j::kMaxJ1939Data);
  cgw::fuzz::check_j1939_payload(id, payload);

  // Identifiers of tools: a frame of this group carries its identifier back unchanged.
  const can_frame f = j::make_frame(id, payload);
  CGW_FUZZ_CHECK(j::parse_can_id(f.can_id) == id);
  CGW_FUZZ_CHECK(f.len == (payload.size() < 8 ? payload.size() : 8));
  return 0;
}
