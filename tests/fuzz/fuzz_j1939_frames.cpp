// Fuzzes J1939 frame streams as compass-decode --profile j1939 reads them: identifiers
// (can/j1939/j1939_id.hpp), BAM transport reassembly (tp_bam_assembler.hpp) and the payload
// decoders on single frames and reassembled messages (the frame text of tools/compass-decode).
#include <cstddef>
#include <cstdint>

#include "can/j1939/j1939_id.hpp"
#include "can/j1939/j1939_message.hpp"
#include "can/j1939/tp_bam_assembler.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/j1939_checks.hpp"
#include "tools/compass-decode/j1939_frame_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace j = cgw::can::j1939;
  j::BamAssembler bam;
  cgw::can::J1939FrameText text{cgw::can::J1939DecodeOptions{}};
  cgw::fuzz::for_each_frame(data, size, [&](const cgw::fuzz::FrameRecord& r) {
    const can_frame& f = r.frame;
    (void)text.describe_record(
        cgw::can::CandumpRecord{.interface = "can0", .frame = f, .fd = f.len > CAN_MAX_DLEN});
    const auto id = j::parse_can_id(f.can_id);
    if (!id) return;
    CGW_FUZZ_CHECK(j::to_can_id(*id) == (f.can_id & (CAN_EFF_MASK | CAN_EFF_FLAG)));
    const auto bytes = cgw::fuzz::frame_bytes(f);
    if (id->destination != j::kGlobalAddress) {
      cgw::fuzz::check_j1939_payload(*id, bytes);
      return;
    }
    if (id->pgn == j::kPgnTpConnectionManagement) {
      (void)bam.on_connection_management(id->source, bytes);
    } else if (id->pgn == j::kPgnTpDataTransfer) {
      const j::BamAssembler::Step s = bam.on_data_transfer(id->source, bytes);
      if (s.kind != j::BamAssembler::Step::Kind::completed) return;
      // A BAM announces 9..1785 bytes; the message is exactly that long.
      CGW_FUZZ_CHECK(s.payload.size() == s.size);
      CGW_FUZZ_CHECK(s.size >= 9 && s.size <= j::kMaxJ1939Data);
      cgw::fuzz::check_j1939_payload(j::J1939Id{.priority = id->priority,
                                                .pgn = s.pgn,
                                                .source = id->source,
                                                .destination = j::kGlobalAddress},
                                     s.payload);
    } else {
      cgw::fuzz::check_j1939_payload(*id, bytes);
    }
  });
  return 0;
}
