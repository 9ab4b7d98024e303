#include "calib/estimator_options.hpp"

namespace cgw::calib {

std::string_view to_string(Method m) noexcept {
  return m == Method::paper ? "paper" : "plane";
}

std::optional<Method> method_from_string(std::string_view name) noexcept {
  if (name == "plane") return Method::plane;
  if (name == "paper") return Method::paper;
  return std::nullopt;
}

}  // namespace cgw::calib
