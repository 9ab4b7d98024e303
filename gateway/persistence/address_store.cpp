#include "gateway/persistence/address_store.hpp"

#include <charconv>

#include "gateway/persistence/atomic_file.hpp"

namespace cgw::gateway {

namespace {
constexpr std::uint8_t kMaxClaimableAddress = 252;  // 253 null-adjacent, 254 null, 255 global
}

std::filesystem::path address_file_path(const std::filesystem::path& calibration_file,
                                        std::string_view profile) {
  return calibration_file.parent_path() / (std::string(profile) + ".address");
}

std::optional<std::uint8_t> load_address(const std::filesystem::path& path) noexcept {
  const FileRead r = read_small_file(path, 16);
  if (r.status != FileRead::Status::ok) return std::nullopt;
  std::string_view text = r.bytes;
  if (!text.empty() && text.back() == '\n') text.remove_suffix(1);
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty() ||
      value > kMaxClaimableAddress) {
    return std::nullopt;
  }
  return static_cast<std::uint8_t>(value);
}

std::string store_address(const std::filesystem::path& path, std::uint8_t address) noexcept {
  try {
    const std::string text = std::to_string(address) + "\n";
    if (auto e = write_file_atomically(path, text)) return e->message;
    return {};
  } catch (const std::exception& e) {  // std::to_string may throw bad_alloc only
    return e.what();
  }
}

}  // namespace cgw::gateway
