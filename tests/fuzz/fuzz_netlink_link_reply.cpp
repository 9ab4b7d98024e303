// Fuzzes the rtnetlink link-report decoder (can/netlink_link_report.hpp), which reads what the
// kernel answers about the CAN interface: the first 4 bytes are the sequence number to match,
// the rest the datagram. A report must be self-consistent whatever the bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "can/netlink_link_report.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  std::uint32_t seq = 0;
  std::memcpy(&seq, data, sizeof seq);
  const cgw::can::LinkReply r =
      cgw::can::decode_link_reply(std::span<const std::uint8_t>(data + 4, size - 4), seq);
  if (r.kind == cgw::can::LinkReplyKind::report) {
    CGW_FUZZ_CHECK(r.report.kind().size() <= cgw::can::InterfaceReport::kMaxKind);
    if (r.report.can_state) CGW_FUZZ_CHECK(!cgw::can::can_state_name(*r.report.can_state).empty());
  }
  if (r.kind == cgw::can::LinkReplyKind::error) CGW_FUZZ_CHECK(r.error > 0);
  return 0;
}
