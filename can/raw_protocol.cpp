#include "can/raw_protocol.hpp"

#include <cerrno>

#include <net/if.h>

namespace cgw::can {

int interface_index(const std::string& name, std::error_code& ec) noexcept {
  ec.clear();
  if (name.empty() || name.size() >= IFNAMSIZ) {
    ec = std::make_error_code(std::errc::invalid_argument);
    return 0;
  }
  const unsigned index = ::if_nametoindex(name.c_str());
  if (index == 0) {
    ec = std::error_code(errno, std::generic_category());
    return 0;
  }
  return static_cast<int>(index);
}

}  // namespace cgw::can
