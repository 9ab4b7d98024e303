// The source address a claiming profile (NMEA 2000) last claimed, kept across restarts so the
// node comes back where the network knows it (NMEA 2000 certification asks for this). One small
// text file beside the calibration, "<profile>.address", holding the decimal address and a
// newline, replaced atomically (gateway/persistence/atomic_file.hpp). A missing, unreadable or
// damaged file is not an error at start-up: the configured preferred address is used.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace cgw::gateway {

// <directory of calibration_file>/<profile>.address
std::filesystem::path address_file_path(const std::filesystem::path& calibration_file,
                                        std::string_view profile);

// The kept address, if the file holds one in 0..252.
std::optional<std::uint8_t> load_address(const std::filesystem::path& path) noexcept;

// Writes it atomically; "" on success, else the error text (operation, path, errno text).
std::string store_address(const std::filesystem::path& path, std::uint8_t address) noexcept;

}  // namespace cgw::gateway
