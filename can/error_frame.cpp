#include "can/error_frame.hpp"

#include <linux/can/error.h>

namespace cgw::can {

std::optional<ErrorFrameInfo> classify_error_frame(const can_frame& f) noexcept {
  if ((f.can_id & CAN_ERR_FLAG) == 0) return std::nullopt;
  const canid_t cls = f.can_id & CAN_ERR_MASK;
  // Bytes the frame does not carry count as 0 ("unspecified").
  const auto byte = [&f](std::size_t i) -> std::uint8_t { return i < f.len ? f.data[i] : 0; };

  ErrorFrameInfo e;
  e.tx_timeout = (cls & CAN_ERR_TX_TIMEOUT) != 0;
  e.lost_arbitration = (cls & CAN_ERR_LOSTARB) != 0;
  e.protocol_violation = (cls & CAN_ERR_PROT) != 0;
  e.transceiver_fault = (cls & CAN_ERR_TRX) != 0 && byte(4) != CAN_ERR_TRX_UNSPEC;
  e.no_ack = (cls & CAN_ERR_ACK) != 0;
  e.bus_error = (cls & CAN_ERR_BUSERROR) != 0;
  e.restarted = (cls & CAN_ERR_RESTARTED) != 0;

  if ((cls & CAN_ERR_CRTL) != 0) {
    const std::uint8_t c = byte(1);
    e.rx_overflow = (c & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
    e.tx_overflow = (c & CAN_ERR_CRTL_TX_OVERFLOW) != 0;
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      e.state = ControllerState::passive;
    } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      e.state = ControllerState::warning;
    } else if ((c & CAN_ERR_CRTL_ACTIVE) != 0) {
      e.state = ControllerState::active;
    }
  }
  if (e.restarted) e.state = ControllerState::active;
  if ((cls & CAN_ERR_BUSOFF) != 0) e.state = ControllerState::bus_off;  // wins over everything
  if ((cls & CAN_ERR_CNT) != 0) {
    e.tx_error_count = byte(6);
    e.rx_error_count = byte(7);
  }
  return e;
}

std::string describe(const ErrorFrameInfo& e) {
  std::string out;
  const auto add = [&out](const char* what) {
    if (!out.empty()) out += ", ";
    out += what;
  };
  switch (e.state) {
    case ControllerState::bus_off:
      add("bus-off");
      break;
    case ControllerState::passive:
      add("error-passive");
      break;
    case ControllerState::warning:
      add("error-warning");
      break;
    case ControllerState::active:
      add(e.restarted ? "restarted" : "error-active");
      break;
    case ControllerState::unchanged:
      break;
  }
  if (e.rx_overflow) add("controller rx overflow");
  if (e.tx_overflow) add("controller tx overflow");
  if (e.tx_timeout) add("tx timeout");
  if (e.lost_arbitration) add("lost arbitration");
  if (e.protocol_violation) add("protocol violation");
  if (e.transceiver_fault) add("transceiver fault");
  if (e.no_ack) add("no ack");
  if (e.bus_error) add("bus error");
  if (e.tx_error_count || e.rx_error_count) {
    if (out.empty()) out = "error counters";
    out += " (tx " + std::to_string(e.tx_error_count.value_or(0)) + ", rx " +
           std::to_string(e.rx_error_count.value_or(0)) + ")";
  }
  if (out.empty()) out = "unspecified error";
  return out;
}

}  // namespace cgw::can
