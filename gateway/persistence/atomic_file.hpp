// Small-file I/O for durable state: whole-file reads with a size cap, and atomic replacement
// (temp file in the same directory, write, fsync, rename over the target, fsync the directory),
// so that after a crash or power cut at any instant the target holds either the old or the new
// content, never a mixture. Errors are values carrying the operation, the path and the errno
// text; nothing here throws.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace cgw::gateway {

struct FileError {
  int error_number = 0;  // errno
  std::string message;   // e.g. "fsync /var/lib/x/.calibration.json.tmp.Ab12Cd: I/O error"
};

struct FileRead {
  enum class Status { ok, missing, failed } status = Status::failed;
  std::string bytes;               // when ok
  std::optional<FileError> error;  // when failed
};

// The whole file, if it is a regular file of at most max_bytes.
FileRead read_small_file(const std::filesystem::path& path, std::size_t max_bytes) noexcept;

// Replaces `path` with `bytes` atomically and durably (file mode 0644). On failure `path` is
// untouched and the temp file removed.
std::optional<FileError> write_file_atomically(const std::filesystem::path& path,
                                               std::string_view bytes) noexcept;

// rename(from, to), then fsync of to's directory.
std::optional<FileError> rename_durably(const std::filesystem::path& from,
                                        const std::filesystem::path& to) noexcept;

// The name prefix of the temp files write_file_atomically uses for `path`: ".<name>.tmp.".
std::string temp_file_prefix(const std::filesystem::path& path);

// Removes temp files of `path` left behind by interrupted writes; returns how many.
std::size_t remove_stale_temp_files(const std::filesystem::path& path) noexcept;

}  // namespace cgw::gateway
