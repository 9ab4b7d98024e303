#include "gateway/serial/parse_result.hpp"

namespace cgw::serial {

std::string_view to_string(RejectReason r) noexcept {
  switch (r) {
    case RejectReason::empty:
      return "empty";
    case RejectReason::too_long:
      return "too_long";
    case RejectReason::non_printable:
      return "non_printable";
    case RejectReason::bad_checksum:
      return "bad_checksum";
    case RejectReason::missing_checksum:
      return "missing_checksum";
    case RejectReason::wrong_field_count:
      return "wrong_field_count";
    case RejectReason::not_a_number:
      return "not_a_number";
    case RejectReason::out_of_range:
      return "out_of_range";
    case RejectReason::unsupported_unit:
      return "unsupported_unit";
    case RejectReason::unknown_sentence:
      return "unknown_sentence";
    case RejectReason::no_value:
      return "no_value";
    case RejectReason::implausible_field:
      return "implausible_field";
    case RejectReason::other_heading_source:
      return "other_heading_source";
  }
  return "?";
}

std::string_view to_string(DeviceMessageKind k) noexcept {
  switch (k) {
    case DeviceMessageKind::banner:
      return "banner";
    case DeviceMessageKind::invalid_command_reply:
      return "invalid_command_reply";
    case DeviceMessageKind::command_ack:
      return "command_ack";
    case DeviceMessageKind::config_reply:
      return "config_reply";
    case DeviceMessageKind::raw_sentence:
      return "raw_sentence";
  }
  return "?";
}

}  // namespace cgw::serial
