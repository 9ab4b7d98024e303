// Small frames for the transport and queue tests: an ID and a one-byte payload that tells
// successive values apart.
#pragma once

#include <cstdint>

#include <linux/can.h>

namespace cgw::can::test {

inline can_frame frame(canid_t id, std::uint8_t value) {
  can_frame f{};
  f.can_id = id;
  f.len = 1;
  f.data[0] = value;
  return f;
}

}  // namespace cgw::can::test
