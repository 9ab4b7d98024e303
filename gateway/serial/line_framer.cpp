#include "gateway/serial/line_framer.hpp"

#include <stdexcept>
#include <string>

namespace cgw::serial {

LineFramer::LineFramer(std::size_t max_line_length) : max_line_length_(max_line_length) {
  if (max_line_length == 0 || max_line_length > kMaxLineLength) {
    throw std::invalid_argument("line length cap must be 1.." + std::to_string(kMaxLineLength) +
                                ", got " + std::to_string(max_line_length));
  }
}

}  // namespace cgw::serial
