// Classification of SocketCAN error frames (CAN_ERR_FLAG set, <linux/can/error.h>) into what the
// gateway cares about: the controller's fault-confinement state (error active, warning, passive,
// bus-off), restarts, and controller/transceiver problems worth counting. Pure.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <linux/can.h>

namespace cgw::can {

// What an error frame says about the controller's state, worst first.
enum class ControllerState : std::uint8_t { unchanged, active, warning, passive, bus_off };

struct ErrorFrameInfo {
  ControllerState state = ControllerState::unchanged;
  bool restarted = false;           // CAN_ERR_RESTARTED: back to error active after bus-off
  bool tx_timeout = false;          // CAN_ERR_TX_TIMEOUT
  bool rx_overflow = false;         // controller RX buffer overflow (frames lost)
  bool tx_overflow = false;         // controller TX buffer overflow
  bool lost_arbitration = false;    // CAN_ERR_LOSTARB
  bool protocol_violation = false;  // CAN_ERR_PROT
  bool transceiver_fault = false;   // CAN_ERR_TRX with a non-zero status
  bool no_ack = false;              // CAN_ERR_ACK
  bool bus_error = false;           // CAN_ERR_BUSERROR
  std::optional<std::uint8_t> tx_error_count;  // CAN_ERR_CNT: data[6]
  std::optional<std::uint8_t> rx_error_count;  //              data[7]
};

// nullopt when `f` is not an error frame.
std::optional<ErrorFrameInfo> classify_error_frame(const can_frame& f) noexcept;

// A short human description ("bus-off", "error-passive (tx 128, rx 0)", ...), for logs and the
// decoder tool.
std::string describe(const ErrorFrameInfo& e);

}  // namespace cgw::can
