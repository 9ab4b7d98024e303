// Writes the message catalog (can/message_catalog.hpp) as DBC text (Vector DBC format, as read by
// CANdb++, canmatrix, cantools). The shipped dbc/compass_gateway.dbc is dbc_text() of the default
// scheme; a test and the build compare the two, so the file cannot drift from the encoder.
//
// Besides the signals it writes: CM_ for every node, message and signal (each signal's comment
// ends with its range, out-of-range rule and not-available raw value); GenMsgCycleTime (and
// GenMsgCycleTimeFast) per message; VFrameFormat; GenSigStartValue = the not-available raw value
// (what a receiver should assume before the first frame); VAL_ tables from the wire enums, plus
// the not-available raw value named "NotAvailable" on every signal.
#pragma once

#include <string>

#include "can/id_scheme.hpp"

namespace cgw::can {

std::string dbc_text(const IdScheme& ids);

// The DBC's identifier of a frame ID: CAN_EFF_FLAG stays as bit 31 (the DBC convention).
std::uint32_t dbc_message_id(canid_t id) noexcept;

}  // namespace cgw::can
