// Reassembly of J1939-21 broadcast multi-packet messages (BAM) from raw frames, for tools that
// read candump logs (compass-decode): the gateway itself never needs it, the kernel's J1939
// stack does the transport protocol. A TP.CM BAM (PGN 60416 to global, control byte 32: size,
// packet count, PGN) from a source starts a message; its TP.DT frames (PGN 60160 to global:
// sequence number 1..n, 7 data bytes) must follow in order; the last one completes it (the
// padding beyond `size` is cut off). A new BAM from the same source replaces an unfinished one;
// a packet out of order drops it. Timing (J1939-21's 750 ms T1) is not checked. Connection-mode
// transfers (RTS/CTS, to one address) are recognised by parse_tp_cm but not reassembled.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace cgw::can::j1939 {

inline constexpr std::uint8_t kTpControlRts = 16;
inline constexpr std::uint8_t kTpControlCts = 17;
inline constexpr std::uint8_t kTpControlEndOfMessageAck = 19;
inline constexpr std::uint8_t kTpControlBam = 32;
inline constexpr std::uint8_t kTpControlAbort = 255;
inline constexpr std::uint8_t kTpPriority = 7;  // J1939-21's default for TP.CM and TP.DT

// A TP.CM payload (8 bytes): control byte, and for RTS/BAM the size, packet count and PGN (for
// CTS/EoMA/Abort only `control` and `pgn` mean anything here).
struct TpConnectionManagement {
  std::uint8_t control = 0;
  std::uint16_t size = 0;
  std::uint8_t packets = 0;
  std::uint32_t pgn = 0;
};
std::optional<TpConnectionManagement> parse_tp_cm(std::span<const std::uint8_t> payload) noexcept;

class BamAssembler {
 public:
  struct Step {
    enum class Kind : std::uint8_t {
      started,    // a BAM announced a message
      packet,     // a TP.DT packet of a message in progress
      completed,  // the last packet: `payload` holds the message
      ignored,    // not usable: see `note`
    };
    Kind kind = Kind::ignored;
    std::uint32_t pgn = 0;
    std::uint8_t sequence = 0;              // packet number (TP.DT)
    std::uint8_t packets = 0;               // announced packet count
    std::uint16_t size = 0;                 // announced size
    std::span<const std::uint8_t> payload;  // completed only; valid until the next call
    std::string_view note;                  // why ignored, or what a start replaced
  };

  // A TP.CM frame to global from `source`.
  Step on_connection_management(std::uint8_t source, std::span<const std::uint8_t> payload);
  // A TP.DT frame to global from `source`.
  Step on_data_transfer(std::uint8_t source, std::span<const std::uint8_t> payload);

 private:
  struct Partial {
    std::uint32_t pgn = 0;
    std::uint16_t size = 0;
    std::uint8_t packets = 0;
    std::uint8_t next = 1;
    std::vector<std::uint8_t> data;
  };
  std::map<std::uint8_t, Partial> partial_;
  std::vector<std::uint8_t> done_;
};

}  // namespace cgw::can::j1939
